"""Types of `_enums.py`: the members its enums get at import (those of the core crates
from `_native._enum_tables()`), written out for type checkers; stubtest checks them
against the built module."""

import enum

class _RaiEnum(enum.IntEnum):  # type: ignore[misc]  # the base of the enums below, no members of its own
    def __str__(self) -> str: ...
    def __repr__(self) -> str: ...
    def __format__(self, spec: str) -> str: ...

class ST(_RaiEnum):
    none = -1
    box = 0
    sphere = 1
    capsule = 2
    mesh = 3
    cylinder = 4
    marker = 5
    pointCloud = 6
    ssCvx = 7
    ssBox = 8
    ssCylinder = 9
    ssBoxElip = 10
    quad = 11
    camera = 12
    sdf = 13

class JT(_RaiEnum):
    none = 0
    hingeX = 1
    hingeY = 2
    hingeZ = 3
    hinge = 7
    transX = 4
    transY = 5
    transZ = 6
    transXY = 9
    trans3 = 10
    transXYPhi = 11
    transYPhi = 12
    universal = 13
    rigid = 14
    quatBall = 15
    phiTransXY = 16
    XBall = 17
    free = 18
    generic = 19
    tau = 20

class FS(_RaiEnum):
    position = 0
    positionDiff = 1
    positionRel = 2
    quaternion = 3
    quaternionDiff = 4
    quaternionRel = 5
    pose = 6
    poseDiff = 7
    poseRel = 8
    vectorX = 9
    vectorXDiff = 10
    vectorXRel = 11
    vectorY = 12
    vectorYDiff = 13
    vectorYRel = 14
    vectorZ = 15
    vectorZDiff = 16
    vectorZRel = 17
    scalarProductXX = 18
    scalarProductXY = 19
    scalarProductXZ = 20
    scalarProductYX = 21
    scalarProductYY = 22
    scalarProductYZ = 23
    scalarProductZZ = 24
    gazeAt = 25
    angularVel = 26
    accumulatedCollisions = 27
    jointLimits = 28
    distance = 29
    negDistance = 29
    oppose = 30
    qItself = 31
    jointState = 31
    aboveBox = 33
    insideBox = 34
    pairCollision_negScalar = 35
    pairCollision_vector = 36
    pairCollision_normal = 37
    pairCollision_p1 = 38
    pairCollision_p2 = 39
    standingAbove = 40
    totalForce = 41
    physics = 42
    contactConstraints = 43
    energy = 44
    EqCenterOfMass = 45
    transAccelerations = 46
    transVelocities = 47
    qQuaternionNorms = 48
    opposeCentral = 49
    linangVel = 50
    AlignXWithDiff = 51
    AlignYWithDiff = 52

class OT(_RaiEnum):
    f = 0
    sos = 1
    ineq = 2
    eq = 3
    ineqB = 4
    ineqP = 5
    none = 6

class OptMethod(_RaiEnum):
    none = 0
    GradientDescent = 1
    Rprop = 2
    LBFGS = 3
    Newton = 4
    AugmentedLag = 5
    LogBarrier = 6
    slackGN_logBarrier = 7
    SquaredPenalty = 8
    singleSquaredPenalty = 9
    slackGN = 10
    NLopt = 11
    Ipopt = 12
    slackGN_Ipopt = 13
    Ceres = 14
    LSBO = 15
    greedy = 16
    NelderMead = 17
    CMA = 18
    LS_CMA = 19
    ES = 20

class SY(_RaiEnum):
    touch = 0
    above = 1
    inside = 2
    oppose = 3
    restingOn = 4
    poseEq = 5
    positionEq = 6
    stableRelPose = 7
    stablePose = 8
    stable = 9
    stableOn = 10
    dynamic = 11
    dynamicOn = 12
    dynamicTrans = 13
    quasiStatic = 14
    quasiStaticOn = 15
    downUp = 16
    stableZero = 18
    contact = 19
    contactStick = 20
    contactComplementary = 21
    bounce = 22
    push = 23
    magic = 24
    magicTrans = 25
    pushAndPlace = 26
    topBoxGrasp = 27
    topBoxPlace = 28
    dampMotion = 29
    identical = 30
    alignByInt = 31
    makeFree = 32
    forceBalance = 33
    relPosY = 34
    touchBoxNormalX = 35
    touchBoxNormalY = 36
    touchBoxNormalZ = 37
    boxGraspX = 38
    boxGraspY = 39
    boxGraspZ = 40
    lift = 41
    stableYPhi = 42
    stableOnX = 43
    stableOnY = 44
    end = 46

class ArgWord(_RaiEnum):
    _left = 0
    _right = 1
    _sequence = 2
    _path = 3

class ControlMode(_RaiEnum):
    none = 0
    position = 1
    velocity = 2
    acceleration = 3
    spline = 5

class SimulationEngine(_RaiEnum):
    physx = 1
    bullet = 2
    kinematic = 3

_left: ArgWord
_right: ArgWord
