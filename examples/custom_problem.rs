//! Your own system in the continuation engine: write `f(x, p)` once over a
//! dual scalar; derivatives, stability, folds, Hopf points and `l1` come for free.
//! Run: `cargo run --release --example custom_problem`
use nanoswim::nalgebra::{allocator::Allocator, Const, DefaultAllocator, OVector, Vector2};
use nanoswim::prelude::*;

/// Brusselator `x' = a - (b+1) x + x^2 y`, `y' = b x - x^2 y`, continued in `b`:
/// equilibrium `(a, b/a)`, Hopf at `b = 1 + a^2` with frequency `a`.
struct Brusselator { a: f64 }
impl Problem for Brusselator {
    type N = Const<2>;
    fn dim(&self) -> Const<2> { Const::<2> }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<2>>, b: D) -> OVector<D, Const<2>>
    where DefaultAllocator: Allocator<Const<2>> {
        let (u, v, a) = (x[0], x[1], D::from(self.a));
        Vector2::new(a - (b + D::one()) * u + u * u * v, b * u - u * u * v)
    }
    fn name(&self) -> &str { "Brusselator" }
}

/// `x' = p - x^2`, `y' = x - y`: a fold at `p = 0`.
struct Fold;
impl Problem for Fold {
    type N = Const<2>;
    fn dim(&self) -> Const<2> { Const::<2> }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<2>>, p: D) -> OVector<D, Const<2>>
    where DefaultAllocator: Allocator<Const<2>> { Vector2::new(p - x[0] * x[0], x[0] - x[1]) }
    fn name(&self) -> &str { "fold" }
}

fn report<P: Problem<N = Const<2>>>(problem: &P, x0: Vector2<f64>, p0: f64, s: ContinuationSettings) -> std::result::Result<(), ContinuationError> {
    let branch = continuation(problem, &x0, p0, s)?;
    println!("{}: {} points, stop {:?}", problem.name(), branch.points.len(), branch.stop_reason);
    for b in &branch.bifurcations {
        print!("  {:?} at p = {:.12} x = ({:.6}, {:.6})", b.kind, b.p, b.x[0], b.x[1]);
        if let Some(h) = b.hopf {
            let sign = match h.l1 { Some(l) if l < 0.0 => "negative (supercritical)", Some(l) if l > 0.0 => "positive (subcritical)", Some(_) => "zero", None => "unknown" };
            print!(", frequency {:.12}, l1 = {:.6e} {sign}", h.omega, h.l1.unwrap_or(f64::NAN));
        }
        println!();
    }
    Ok(())
}

fn main() -> std::result::Result<(), Box<dyn std::error::Error>> {
    let a = 1.5;
    println!("exact Hopf: b = 1 + a^2 = {:.12}, frequency a = {a:.12}", 1.0 + a * a);
    let s = ContinuationSettings { p_min: 1.0, p_max: 5.0, ds_max: 0.05, ..Default::default() };
    report(&Brusselator { a }, Vector2::new(a, 1.0 / a), 1.0, s)?;
    let s = ContinuationSettings { p_min: -1.0, p_max: 1.0, direction: Direction::Backward, ..Default::default() };
    report(&Fold, Vector2::new(1.0, 1.0), 1.0, s)?;
    println!("exact fold: p = 0");
    Ok(())
}
