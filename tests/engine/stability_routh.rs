//! The stability counts of a 4x4 from its characteristic polynomial
//! (Routh–Hurwitz, `stability_scaled`'s fast path) against eigenvalues from a
//! different algorithm (nalgebra's real Schur form of the matrix) and
//! against matrices with known spectra placed at and near the threshold.

use crate::common::Rng;
use nalgebra::{Complex, Matrix4};
use nanoswim::continuation::bialternate::hopf_test;
use nanoswim::continuation::{stability_scaled, Stability};

/// Eigenvalues by nalgebra's Schur form (not the engine's QR).
fn schur_eigenvalues(a: &Matrix4<f64>) -> Vec<Complex<f64>> {
    a.complex_eigenvalues().iter().copied().collect()
}

/// The Parlett–Reinsch balanced form (its Frobenius norm is the scale of the threshold).
fn balanced(a: &Matrix4<f64>) -> Matrix4<f64> {
    let mut b = *a;
    nalgebra::linalg::balancing::balance_parlett_reinsch(&mut b);
    b
}

/// `T B T⁻¹` for a block-diagonal `B` with eigenvalues `re ± i im` and `r1`, `r2`.
fn conjugated(rng: &mut Rng, block: [f64; 4]) -> Matrix4<f64> {
    let [re, im, r1, r2] = block;
    let b = Matrix4::new(re, im, 0.0, 0.0, -im, re, 0.0, 0.0, 0.0, 0.0, r1, 0.0, 0.0, 0.0, 0.0, r2);
    loop {
        let t = Matrix4::from_fn(|i, j| rng.uniform(-1.0, 1.0) + if i == j { 2.0 } else { 0.0 });
        if let Some(ti) = t.try_inverse() {
            return t * b * ti;
        }
    }
}

/// Every count of `st` checked against the Schur eigenvalues of `a` where
/// those are clear of the threshold (by more than `margin` times the scale);
/// returns whether the polynomial path was taken.
fn check(a: &Matrix4<f64>, st: &Stability<nalgebra::Const<4>>, margin: f64) -> bool {
    let b = balanced(a);
    let s = b.norm();
    let ev = schur_eigenvalues(a);
    // the two paths of one Stability never disagree: the polynomial count
    // equals the count of its own (lazily computed) eigenvalues
    let own = st.eigenvalues().unwrap();
    assert_eq!(st.n_unstable, own.iter().filter(|l| l.re > st.threshold).count(), "{a}: {own:?}");
    assert_eq!(st.hopf_test_sign(), nanoswim::continuation::bialternate::hopf_test_sign(own), "{a}: {own:?}");
    if ev.iter().all(|l| (l.re - st.threshold).abs() > margin * s) {
        let want = ev.iter().filter(|l| l.re > st.threshold).count();
        assert_eq!(st.n_unstable, want, "{a}: Schur {ev:?}, threshold {}", st.threshold);
    }
    // Hopf sign against Π (λᵢ + λⱼ) of the Schur eigenvalues and the LU of 2A ⊙ I (A balanced)
    let mut prod = Complex::new(1.0, 0.0);
    let mut smallest = f64::INFINITY;
    for i in 0..4 {
        for j in (i + 1)..4 {
            prod *= ev[i] + ev[j];
            smallest = smallest.min((ev[i] + ev[j]).norm());
        }
    }
    if smallest > margin * s {
        assert_eq!(st.hopf_test_sign(), prod.re.signum(), "{a}: {ev:?}");
        assert_eq!(st.hopf_test_sign(), hopf_test(&b, own).0, "{a}");
    }
    st.from_characteristic_polynomial()
}

#[test]
fn routh_hurwitz_count_equals_the_eigenvalue_count_on_random_and_graded_matrices() {
    let mut rng = Rng::new(0x5eed_4a4a);
    let (mut fast, mut total) = (0usize, 0usize);
    for k in 0..6000 {
        let scale = 10f64.powf(rng.uniform(-8.0, 8.0));
        let mut a = Matrix4::from_fn(|_, _| rng.uniform(-1.0, 1.0));
        // mostly stable or one unstable root (the polynomial path's domain)
        let shift = rng.uniform(-0.5, 2.5);
        a -= Matrix4::identity() * shift;
        if k % 3 == 1 {
            // graded: a diagonal similarity over 8 decades (balancing undoes it)
            let d: Vec<f64> = (0..4).map(|_| 10f64.powf(rng.uniform(-4.0, 4.0))).collect();
            a = Matrix4::from_fn(|i, j| a[(i, j)] * d[i] / d[j]);
        }
        a *= scale;
        let st = stability_scaled(&a, 0.0, 64.0).unwrap();
        fast += check(&a, &st, 1e-7) as usize;
        total += 1;
    }
    // the polynomial path carries most of them (else this test shows nothing)
    eprintln!("polynomial path taken {fast} of {total}");
    assert!(fast * 2 > total, "polynomial path taken {fast} of {total}");
}

#[test]
fn routh_hurwitz_count_at_and_near_the_threshold() {
    // known spectra with a real root or a complex pair at tol (1 ± 10^-k);
    // the absolute floor tol dominates the rounding term, so the threshold is tol
    let mut rng = Rng::new(77);
    let tol = 1e-3;
    let mut fast = 0usize;
    for k in 1..=13 {
        for sgn in [-1.0, 1.0] {
            let near = tol * (1.0 + sgn * 10f64.powi(-k));
            for trial in 0..40 {
                let far = -rng.uniform(0.5, 3.0);
                let im = rng.uniform(0.3, 2.0);
                let (block, want) = if trial % 2 == 0 {
                    // real root near the threshold, a stable pair and a stable real root
                    ([far, im, near, -rng.uniform(0.1, 1.0)], (sgn > 0.0) as usize)
                } else {
                    // complex pair near the threshold (2 unstable when above)
                    ([near, im, far, -rng.uniform(0.1, 1.0)], 2 * (sgn > 0.0) as usize)
                };
                let a = conjugated(&mut rng, block);
                let st = stability_scaled(&a, tol, 64.0).unwrap();
                assert_eq!(st.threshold, tol);
                fast += check(&a, &st, 1e-7) as usize;
                // against the construction, where the distance is far above rounding
                if k <= 8 {
                    assert_eq!(st.n_unstable, want, "k = {k}, sign {sgn}, trial {trial}: {:?}", st.eigenvalues());
                }
            }
        }
    }
    eprintln!("polynomial path taken {fast} of 1040");
    assert!(fast > 100, "polynomial path taken {fast} times");
}
