//! Brute-force quadrature over the hemisphere about `n`, independent of the projection /
//! boolean-operation / Lambert machinery of the parent module.
//!
//! Directions: ω(α, φ) = sin α (cos φ t1 + sin φ t2) + cos α n, α ∈ [0, π/2], φ ∈ [0, 2π).
//! Visibility of a direction is decided by ray tests only: the ray from P must hit the opening's
//! polygon (t > 0) and no occluder polygon anywhere along it (t > 0). Sky if ω.z > 0, ground if
//! ω.z < 0.
//!
//! For a fixed φ the visibility along α changes only where the meridian crosses a polygon's
//! boundary (each convex polygon meets the meridian plane in one segment, whose end directions
//! are computed from the plane–polygon intersection) or the horizon. Between consecutive such
//! breakpoints the state is constant and is found by a ray test at the midpoint; the smooth
//! integrand L(ω) cos α sin α is then integrated there by Gauss–Legendre (ground: in closed form).
//! The resulting function of φ is continuous, smooth between known events (vertex azimuths,
//! edges crossing the horizon or the surface plane, edge crossings seen from P), which are its
//! initial breakpoints; it is integrated by adaptive Gauss–Kronrod (7-15) to a relative 1e-10
//! (with an absolute floor of 1e-14 of the luminance scale).

#![allow(clippy::excessive_precision)] // QUADPACK's constants, kept verbatim.

use super::{newell_normal, Opening, Parts};
use glam::DVec3;
use std::f64::consts::{FRAC_PI_2, PI};

/// Options of the brute-force quadrature.
#[derive(Clone, Copy, Debug)]
pub struct BruteOptions {
    /// Relative tolerance of the adaptive φ integration.
    pub rel_tol: f64,
    /// Gauss–Legendre nodes per constant-visibility α interval.
    pub gl_nodes: usize,
    /// Maximum bisection depth of the adaptive φ integration.
    pub max_depth: u32,
}

impl Default for BruteOptions {
    fn default() -> Self {
        BruteOptions {
            rel_tol: 1e-10,
            gl_nodes: 24,
            max_depth: 30,
        }
    }
}

struct Poly {
    v: Vec<DVec3>,
    nrm: DVec3,
}

impl Poly {
    fn new(v: &[DVec3]) -> Poly {
        Poly {
            v: v.to_vec(),
            nrm: newell_normal(v),
        }
    }

    /// Does the ray p + tω, t > 0, hit the (convex) polygon?
    fn hit(&self, p: DVec3, w: DVec3) -> bool {
        let denom = w.dot(self.nrm);
        if denom == 0.0 {
            return false;
        }
        let t = (self.v[0] - p).dot(self.nrm) / denom;
        if t <= 0.0 {
            return false;
        }
        let x = p + w * t;
        let k = self.v.len();
        for i in 0..k {
            let a = self.v[i];
            let b = self.v[(i + 1) % k];
            if (b - a).cross(x - a).dot(self.nrm) < 0.0 {
                return false;
            }
        }
        true
    }
}

struct Brute<'a> {
    p: DVec3,
    n: DVec3,
    t1: DVec3,
    t2: DVec3,
    window: Poly,
    occluders: Vec<Poly>,
    sky: &'a dyn Fn(DVec3) -> f64,
    lg: f64,
    gl_x: Vec<f64>,
    gl_w: Vec<f64>,
    evals: usize,
    /// Largest |sky luminance| met so far.
    lmax: f64,
}

#[derive(Clone, Copy, PartialEq)]
enum State {
    Blocked,
    Sky,
    Ground,
}

impl Brute<'_> {
    fn state(&self, w: DVec3) -> State {
        if !self.window.hit(self.p, w) {
            return State::Blocked;
        }
        if self.occluders.iter().any(|o| o.hit(self.p, w)) {
            return State::Blocked;
        }
        if w.z > 0.0 {
            State::Sky
        } else if w.z < 0.0 {
            State::Ground
        } else {
            State::Blocked
        }
    }

    /// ∫_0^{π/2} [visible] L(ω) cos α sin α dα for the meridian at azimuth φ: (sky, ground).
    fn meridian(&mut self, phi: f64) -> [f64; 2] {
        self.evals += 1;
        let e = self.t1 * phi.cos() + self.t2 * phi.sin();
        let k = self.n.cross(e);
        let mut bps: Vec<f64> = vec![0.0, FRAC_PI_2];
        let push = |r: DVec3, bps: &mut Vec<f64>| {
            let a = r.dot(e).atan2(r.dot(self.n));
            if a > 0.0 && a < FRAC_PI_2 {
                bps.push(a);
            }
        };
        for poly in std::iter::once(&self.window).chain(self.occluders.iter()) {
            let m = poly.v.len();
            let s: Vec<f64> = poly.v.iter().map(|x| k.dot(*x - self.p)).collect();
            for i in 0..m {
                let j = (i + 1) % m;
                if s[i] == 0.0 {
                    push(poly.v[i] - self.p, &mut bps);
                }
                if (s[i] > 0.0 && s[j] < 0.0) || (s[i] < 0.0 && s[j] > 0.0) {
                    let x = poly.v[i] + (poly.v[j] - poly.v[i]) * (s[i] / (s[i] - s[j]));
                    push(x - self.p, &mut bps);
                }
            }
        }
        // Horizon: sin α e.z + cos α n.z = 0.
        let h = (-self.n.z).atan2(e.z);
        for a in [h - PI, h, h + PI] {
            if a > 0.0 && a < FRAC_PI_2 {
                bps.push(a);
            }
        }
        bps.sort_by(|a, b| a.total_cmp(b));
        let mut out = [0.0, 0.0];
        for w in bps.windows(2) {
            let (a0, a1) = (w[0], w[1]);
            if a1 - a0 <= 1e-15 {
                continue;
            }
            let am = 0.5 * (a0 + a1);
            let dir = |a: f64| e * a.sin() + self.n * a.cos();
            match self.state(dir(am)) {
                State::Blocked => {}
                State::Ground => {
                    out[1] += self.lg * 0.5 * (a1.sin().powi(2) - a0.sin().powi(2));
                }
                State::Sky => {
                    let (c, hw) = (0.5 * (a0 + a1), 0.5 * (a1 - a0));
                    let mut s = 0.0;
                    for (x, wt) in self.gl_x.iter().zip(&self.gl_w) {
                        let a = c + hw * x;
                        let l = (self.sky)(dir(a));
                        self.lmax = self.lmax.max(l.abs());
                        s += wt * l * a.cos() * a.sin();
                    }
                    out[0] += hw * s;
                }
            }
        }
        out
    }

    fn gk15(&mut self, a: f64, b: f64) -> ([f64; 2], f64) {
        let c = 0.5 * (a + b);
        let h = 0.5 * (b - a);
        let mut k = [0.0; 2];
        let mut g = [0.0; 2];
        for i in 0..8 {
            let x = XGK[i];
            let pts: &[f64] = if x == 0.0 { &[0.0] } else { &[-1.0, 1.0] };
            for sgn in pts {
                let f = self.meridian(c + h * x * sgn);
                for q in 0..2 {
                    k[q] += WGK[i] * f[q];
                    if i % 2 == 1 {
                        g[q] += WG[i / 2] * f[q];
                    }
                }
            }
        }
        let kk = [k[0] * h, k[1] * h];
        let err = ((k[0] - g[0]) * h).abs() + ((k[1] - g[1]) * h).abs();
        (kk, err)
    }

    fn adapt(&mut self, a: f64, b: f64, tol_per_len: f64, depth: u32, max_depth: u32) -> [f64; 2] {
        let (k, err) = self.gk15(a, b);
        if err <= tol_per_len * (b - a) || depth >= max_depth {
            return k;
        }
        let m = 0.5 * (a + b);
        let l = self.adapt(a, m, tol_per_len, depth + 1, max_depth);
        let r = self.adapt(m, b, tol_per_len, depth + 1, max_depth);
        [l[0] + r[0], l[1] + r[1]]
    }
}

/// Brute-force (ray-test) quadrature of the sky and ground illuminance; see the module docs.
pub fn brute_force(
    p: DVec3,
    n: DVec3,
    opening: &Opening,
    sky: &dyn Fn(DVec3) -> f64,
    ground_luminance: f64,
    options: &BruteOptions,
) -> Parts {
    let n = n.normalize();
    let helper = if n.x.abs() < 0.6 { DVec3::X } else { DVec3::Y };
    let t1 = (helper - n * helper.dot(n)).normalize();
    let t2 = n.cross(t1);
    let (gl_x, gl_w) = gauss_legendre(options.gl_nodes);
    let mut b = Brute {
        p,
        n,
        t1,
        t2,
        window: Poly::new(&opening.polygon),
        occluders: opening
            .occluders
            .iter()
            .filter(|o| o.len() >= 3)
            .map(|o| Poly::new(o))
            .collect(),
        sky,
        lg: ground_luminance,
        gl_x,
        gl_w,
        evals: 0,
        lmax: 0.0,
    };
    // Initial breakpoints: every azimuth where the φ-integrand can have a kink or an onset.
    let bps = event_azimuths(p, n, t1, t2, &b.window, &b.occluders);
    // First pass for the scale of the tolerance.
    let mut est = 0.0;
    for w in bps.windows(2) {
        let (k, _) = b.gk15(w[0], w[1]);
        est += k[0].abs() + k[1].abs();
    }
    // Absolute floor at the rounding level of the meridian integrals (1e-14 of the luminance
    // scale), so that a tiny visible region doesn't demand an unreachable accuracy.
    let l_ref = b
        .lmax
        .max(ground_luminance.abs())
        .max((b.sky)(n).abs())
        .max(1e-300);
    let tol_per_len = (options.rel_tol * est).max(1e-14 * l_ref) / (2.0 * PI);
    let mut out = [0.0; 2];
    for w in bps.windows(2) {
        if w[1] - w[0] <= 0.0 {
            continue;
        }
        let r = b.adapt(w[0], w[1], tol_per_len, 0, options.max_depth);
        out[0] += r[0];
        out[1] += r[1];
    }
    Parts {
        sky_lux: out[0],
        ground_lux: out[1],
    }
}

/// Azimuths (about `n`, in [0, 2π]) of the events at which the meridian integral can be
/// non-smooth: polygon vertices; polygon edges crossing the horizontal plane through P or the
/// surface plane n·(X−P) = 0; edges of different polygons crossing as seen from P; the horizon
/// meeting the hemisphere's rim. Between them the integrand is smooth, so Gauss–Kronrod can't
/// miss an onset that starts between its nodes.
fn event_azimuths(
    p: DVec3,
    n: DVec3,
    t1: DVec3,
    t2: DVec3,
    window: &Poly,
    occluders: &[Poly],
) -> Vec<f64> {
    let mut phis: Vec<f64> = vec![0.0, 2.0 * PI];
    let mut add = |r: DVec3| {
        let mut phi = r.dot(t2).atan2(r.dot(t1));
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
        if phi > 0.0 && phi < 2.0 * PI {
            phis.push(phi);
        }
    };
    let polys: Vec<&Poly> = std::iter::once(window).chain(occluders.iter()).collect();
    let edges = |poly: &Poly| -> Vec<(DVec3, DVec3)> {
        let k = poly.v.len();
        (0..k)
            .map(|i| (poly.v[i] - p, poly.v[(i + 1) % k] - p))
            .collect()
    };
    for poly in &polys {
        for (a, b) in edges(poly) {
            add(a);
            for k in [DVec3::Z, n] {
                let (sa, sb) = (k.dot(a), k.dot(b));
                if (sa > 0.0 && sb < 0.0) || (sa < 0.0 && sb > 0.0) {
                    add(a + (b - a) * (sa / (sa - sb)));
                }
            }
        }
    }
    // Edge-edge crossings seen from P.
    let on_arc = |w: DVec3, a: DVec3, b: DVec3, nn: DVec3| {
        a.cross(w).dot(nn) >= 0.0 && w.cross(b).dot(nn) >= 0.0 && w.dot(a + b) > 0.0
    };
    for i in 0..polys.len() {
        for j in i + 1..polys.len() {
            for (a1, b1) in edges(polys[i]) {
                let n1 = a1.cross(b1);
                for (a2, b2) in edges(polys[j]) {
                    let n2 = a2.cross(b2);
                    let d = n1.cross(n2);
                    if d.length() == 0.0 {
                        continue;
                    }
                    for w in [d, -d] {
                        if on_arc(w, a1, b1, n1) && on_arc(w, a2, b2, n2) {
                            add(w);
                        }
                    }
                }
            }
        }
    }
    // The horizon meets the rim n·ω = 0 where ω ∥ n × Z.
    let rim = n.cross(DVec3::Z);
    if rim.length() > 0.0 {
        add(rim);
        add(-rim);
    }
    phis.sort_by(|a, b| a.total_cmp(b));
    phis.dedup_by(|a, b| (*a - *b).abs() < 1e-13);
    phis
}

// Gauss–Kronrod 7-15 (QUADPACK qk15): Kronrod abscissae (odd indices are the Gauss nodes).
const XGK: [f64; 8] = [
    0.991455371120812639206854697526329,
    0.949107912342758524526189684047851,
    0.864864423359769072789712788640926,
    0.741531185599394439863864773280788,
    0.586087235467691130294144845693013,
    0.405845151377397166906606412076961,
    0.207784955007898467600689403773245,
    0.000000000000000000000000000000000,
];
const WGK: [f64; 8] = [
    0.022935322010529224963732008058970,
    0.063092092629978553290700663189204,
    0.104790010322250183839876322541518,
    0.140653259715525918745189590510238,
    0.169004726639267902826583426598550,
    0.190350578064785409913256402421014,
    0.204432940075298892414161999234649,
    0.209482141084727828012999174891714,
];
const WG: [f64; 4] = [
    0.129484966168869693270611432679082,
    0.279705391489276667901467771423780,
    0.381830050505118944950369775488975,
    0.417959183673469387755102040816327,
];

pub use crate::common::quadrature::gauss_legendre;

/// Quadrature-rule sanity check (polynomial exactness of the GK15 and GL constants).
pub fn self_check_quadrature_rules() {
    // GK15 exact to degree 22 on [-1, 1], G7 to degree 13.
    for deg in 0..=22u32 {
        let exact = if deg % 2 == 1 {
            0.0
        } else {
            2.0 / (deg as f64 + 1.0)
        };
        let mut k = 0.0;
        let mut g = 0.0;
        for i in 0..8 {
            let x = XGK[i];
            let f = if x == 0.0 {
                x.powi(deg as i32)
            } else {
                x.powi(deg as i32) + (-x).powi(deg as i32)
            };
            k += WGK[i] * f;
            if i % 2 == 1 {
                g += WG[i / 2] * f;
            }
        }
        assert!(
            (k - exact).abs() < 1e-14,
            "GK15 degree {deg}: {k} vs {exact}"
        );
        if deg <= 13 {
            assert!((g - exact).abs() < 1e-14, "G7 degree {deg}: {g} vs {exact}");
        }
    }
    let (x, w) = gauss_legendre(24);
    for deg in 0..=47u32 {
        let exact = if deg % 2 == 1 {
            0.0
        } else {
            2.0 / (deg as f64 + 1.0)
        };
        let s: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(deg as i32)).sum();
        assert!(
            (s - exact).abs() < 1e-13,
            "GL24 degree {deg}: {s} vs {exact}"
        );
    }
}
