//! Model variants: the first-principles model and the paper's printed one.

use super::scalar::{c, DualScalar};

/// Which reduced model to use.
///
/// The two differ only in the frame-rotation coupling of the `z'`-torque and
/// joint rows (the coefficient `a_3(delta)`, and `a_4 = -a_3/2`, of the
/// paper's eq. SimEquaAiBi; `docs/errata.md` item 6):
///
/// * first principles: `a_3 = 2 (3 + cos d) / (3 (3 - cos d))`,
/// * printed: `a_3 = (6 + cos d (4 + cos d / 3)) / (9 - cos^2 d)`.
///
/// [`ModelVariant::PaperPrinted`] multiplies the rotation coupling entries
/// `R'_{z'z'}` and `R'_{delta z'}` by the ratio printed/first-principles, so
/// that for the paper's simplified parameters it reproduces the printed
/// equations exactly, and for other parameters carries the same relative
/// defect. It exists to reproduce the paper's figures and to show where the
/// printed model departs from the physics. The lab-frame 7-DOF model is always
/// first principles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ModelVariant {
    /// What the derivation gives (default).
    #[default]
    FirstPrinciples,
    /// The paper's printed `a_3(delta)`.
    PaperPrinted,
}

impl ModelVariant {
    /// Both variants, first principles first.
    pub const ALL: [ModelVariant; 2] = [ModelVariant::FirstPrinciples, ModelVariant::PaperPrinted];

    /// Short machine name: `first-principles` or `paper-printed`.
    pub fn name(&self) -> &'static str {
        match self {
            ModelVariant::FirstPrinciples => "first-principles",
            ModelVariant::PaperPrinted => "paper-printed",
        }
    }

    /// Parse [`ModelVariant::name`].
    pub fn from_name(s: &str) -> Option<Self> {
        match s {
            "first-principles" | "fp" => Some(ModelVariant::FirstPrinciples),
            "paper-printed" | "paper" | "pp" => Some(ModelVariant::PaperPrinted),
            _ => None,
        }
    }

    /// Scale applied to the `z'` frame-rotation coupling:
    /// `a_3^printed(delta) / a_3^fp(delta)` or 1.
    pub fn rotation_scale<D: DualScalar>(&self, delta: D) -> D {
        match self {
            ModelVariant::FirstPrinciples => D::one(),
            ModelVariant::PaperPrinted => a3_printed(delta) / a3_first_principles(delta),
        }
    }
}

/// `a_3(delta) = 2 (3 + cos d) / (3 (3 - cos d))`, the first-principles
/// frame-rotation coefficient of the simplified model (`docs/errata.md` item 6).
pub fn a3_first_principles<D: DualScalar>(delta: D) -> D {
    let cd = delta.cos();
    (cd + c::<D>(3.0)) * c::<D>(2.0) / ((c::<D>(3.0) - cd) * c::<D>(3.0))
}

/// `a_3(delta) = (6 + cos d (4 + cos d / 3)) / (9 - cos^2 d)`, as printed in
/// the paper's eq. SimEquaAiBi.
pub fn a3_printed<D: DualScalar>(delta: D) -> D {
    let cd = delta.cos();
    (c::<D>(6.0) + cd * (c::<D>(4.0) + cd / c::<D>(3.0))) / (c::<D>(9.0) - cd * cd)
}
