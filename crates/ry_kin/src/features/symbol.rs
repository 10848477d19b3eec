//! [`FeatureSymbol`]: RAI's feature symbols with the values of `ry.FS`.

/// RAI's feature symbols with the integer values of `ry.FS`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[expect(
    missing_docs,
    reason = "the variants are RAI's FS names; see the module doc and the catalog"
)]
pub enum FeatureSymbol {
    Position = 0,
    PositionDiff = 1,
    PositionRel = 2,
    Quaternion = 3,
    QuaternionDiff = 4,
    QuaternionRel = 5,
    Pose = 6,
    PoseDiff = 7,
    PoseRel = 8,
    VectorX = 9,
    VectorXDiff = 10,
    VectorXRel = 11,
    VectorY = 12,
    VectorYDiff = 13,
    VectorYRel = 14,
    VectorZ = 15,
    VectorZDiff = 16,
    VectorZRel = 17,
    ScalarProductXX = 18,
    ScalarProductXY = 19,
    ScalarProductXZ = 20,
    ScalarProductYX = 21,
    ScalarProductYY = 22,
    ScalarProductYZ = 23,
    ScalarProductZZ = 24,
    GazeAt = 25,
    AngularVel = 26,
    AccumulatedCollisions = 27,
    JointLimits = 28,
    NegDistance = 29,
    Oppose = 30,
    QItself = 31,
    AboveBox = 33,
    InsideBox = 34,
    PairCollisionNegScalar = 35,
    PairCollisionVector = 36,
    PairCollisionNormal = 37,
    PairCollisionP1 = 38,
    PairCollisionP2 = 39,
    StandingAbove = 40,
    TotalForce = 41,
    Physics = 42,
    ContactConstraints = 43,
    Energy = 44,
    EqCenterOfMass = 45,
    TransAccelerations = 46,
    TransVelocities = 47,
    QQuaternionNorms = 48,
    OpposeCentral = 49,
    LinAngVel = 50,
    AlignXWithDiff = 51,
    AlignYWithDiff = 52,
}

/// RAI's names of the symbols with their symbol, in value order (the names of `ry.FS`;
/// `negDistance` and `jointState` are aliases, listed after the name a value prints as).
pub const FS_NAMES: [(&str, FeatureSymbol); 54] = {
    use FeatureSymbol as F;
    [
        ("position", F::Position),
        ("positionDiff", F::PositionDiff),
        ("positionRel", F::PositionRel),
        ("quaternion", F::Quaternion),
        ("quaternionDiff", F::QuaternionDiff),
        ("quaternionRel", F::QuaternionRel),
        ("pose", F::Pose),
        ("poseDiff", F::PoseDiff),
        ("poseRel", F::PoseRel),
        ("vectorX", F::VectorX),
        ("vectorXDiff", F::VectorXDiff),
        ("vectorXRel", F::VectorXRel),
        ("vectorY", F::VectorY),
        ("vectorYDiff", F::VectorYDiff),
        ("vectorYRel", F::VectorYRel),
        ("vectorZ", F::VectorZ),
        ("vectorZDiff", F::VectorZDiff),
        ("vectorZRel", F::VectorZRel),
        ("scalarProductXX", F::ScalarProductXX),
        ("scalarProductXY", F::ScalarProductXY),
        ("scalarProductXZ", F::ScalarProductXZ),
        ("scalarProductYX", F::ScalarProductYX),
        ("scalarProductYY", F::ScalarProductYY),
        ("scalarProductYZ", F::ScalarProductYZ),
        ("scalarProductZZ", F::ScalarProductZZ),
        ("gazeAt", F::GazeAt),
        ("angularVel", F::AngularVel),
        ("accumulatedCollisions", F::AccumulatedCollisions),
        ("jointLimits", F::JointLimits),
        ("distance", F::NegDistance),
        ("negDistance", F::NegDistance),
        ("oppose", F::Oppose),
        ("qItself", F::QItself),
        ("jointState", F::QItself),
        ("aboveBox", F::AboveBox),
        ("insideBox", F::InsideBox),
        ("pairCollision_negScalar", F::PairCollisionNegScalar),
        ("pairCollision_vector", F::PairCollisionVector),
        ("pairCollision_normal", F::PairCollisionNormal),
        ("pairCollision_p1", F::PairCollisionP1),
        ("pairCollision_p2", F::PairCollisionP2),
        ("standingAbove", F::StandingAbove),
        ("totalForce", F::TotalForce),
        ("physics", F::Physics),
        ("contactConstraints", F::ContactConstraints),
        ("energy", F::Energy),
        ("EqCenterOfMass", F::EqCenterOfMass),
        ("transAccelerations", F::TransAccelerations),
        ("transVelocities", F::TransVelocities),
        ("qQuaternionNorms", F::QQuaternionNorms),
        ("opposeCentral", F::OpposeCentral),
        ("linangVel", F::LinAngVel),
        ("AlignXWithDiff", F::AlignXWithDiff),
        ("AlignYWithDiff", F::AlignYWithDiff),
    ]
};

impl FeatureSymbol {
    /// RAI's name of the symbol (`"position"`, `"pairCollision_negScalar"`; `"distance"`
    /// for [`FeatureSymbol::NegDistance`], `"qItself"` for [`FeatureSymbol::QItself`]).
    #[must_use]
    pub fn rai_name(self) -> &'static str {
        FS_NAMES
            .iter()
            .find(|(_, s)| *s == self)
            .map_or("", |(name, _)| name)
    }
}

/// The symbol of an `ry.FS` integer; the value itself when it names none.
impl TryFrom<i32> for FeatureSymbol {
    type Error = i32;

    fn try_from(v: i32) -> Result<FeatureSymbol, i32> {
        FS_NAMES.iter().map(|&(_, s)| s).find(|s| *s as i32 == v).ok_or(v)
    }
}
