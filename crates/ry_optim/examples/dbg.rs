#[path = "../tests/common/mod.rs"]
mod common;
use common::*;
use ry_optim::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map(String::as_str).unwrap_or("ik");
    let method = match args.get(2).map(String::as_str) { Some("al") => Method::AugmentedLag, Some("lb") => Method::LogBarrier, Some("sp") => Method::SquaredPenalty, _ => Method::Sqp };
    let qp = if std::env::var("RY_QP").is_ok() { QpBackend::Clarabel } else { QpBackend::Auto };
    let evals = std::env::var("RY_EVALS").ok().and_then(|v| v.parse().ok()).unwrap_or(1000);
    let o = SolverOptions { verbose: 3, method, qp_backend: qp, stop_evals: evals, ..SolverOptions::default() };
    let mut s = Solver::new(o);
    let r = match which {
        "ik" => { let mut p = ArmIk::new(Arm::target(&[0.5, 0.4, -0.3, 0.6, 0.2, -0.4, 0.1])); s.solve(&mut p, None) }
        "tb" => s.solve(textbook().as_mut(), None),
        "eqo" => s.solve(equality_only().as_mut(), None),
        "far" => { let mut p = ArmIk::new([3.0, 0.0, 1.0]); s.solve(&mut p, None) }
        "obs" => { let t = Arm::target(&[0.5, 0.4, -0.3, 0.6, 0.2, -0.4, 0.1]); let mut p = ArmIk { obstacle: [t[0]+0.05, t[1], t[2]], ..ArmIk::new(t) }; s.solve(&mut p, None) }
        "ineq" => { let mut p = ArmIk { q1_max: Some(-0.3), ..ArmIk::new(Arm::target(&[0.5, 0.4, -0.3, 0.6, 0.2, -0.4, 0.1])) }; s.solve(&mut p, None) }
        "hs" => s.solve(hs071().as_mut(), None),
        "rb" => s.solve(rosenbrock().as_mut(), None),
        "path" => { let mut p = ArmPath::new(40); s.solve(&mut p, None) }
        _ => s.solve(one_d().as_mut(), None),
    };
    match r { Ok(r) => println!("{r} x={:?} stop={:?}", &r.x[..r.x.len().min(7)], r.stop_reason), Err(e) => println!("ERR {e}") }
}
