//! Comfort classes of DGP (Wienold 2009, "Dynamic daylight glare evaluation";
//! EN 17037:2018 puts its glare-protection levels at the same edges: high
//! 0.35, medium 0.40, minimum 0.45).

/// Class edges: below 0.35 imperceptible, below 0.40 perceptible, below
/// 0.45 disturbing, else intolerable.
pub const PERCEPTIBLE_DGP: f64 = 0.35;
pub const DISTURBING_DGP: f64 = 0.40;
pub const INTOLERABLE_DGP: f64 = 0.45;

/// How a DGP value is perceived.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GlareClass {
    Imperceptible,
    Perceptible,
    Disturbing,
    Intolerable,
}

impl GlareClass {
    pub fn of(dgp: f64) -> GlareClass {
        if dgp < PERCEPTIBLE_DGP {
            GlareClass::Imperceptible
        } else if dgp < DISTURBING_DGP {
            GlareClass::Perceptible
        } else if dgp < INTOLERABLE_DGP {
            GlareClass::Disturbing
        } else {
            GlareClass::Intolerable
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            GlareClass::Imperceptible => "imperceptible",
            GlareClass::Perceptible => "perceptible",
            GlareClass::Disturbing => "disturbing",
            GlareClass::Intolerable => "intolerable",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_class_edges_belong_to_the_upper_class() {
        assert_eq!(GlareClass::of(0.3499), GlareClass::Imperceptible);
        assert_eq!(GlareClass::of(0.35), GlareClass::Perceptible);
        assert_eq!(GlareClass::of(0.40), GlareClass::Disturbing);
        assert_eq!(GlareClass::of(0.45), GlareClass::Intolerable);
        assert_eq!(GlareClass::of(1.0).name(), "intolerable");
    }
}
