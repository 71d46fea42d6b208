//! Derivatives of a smooth curve from its values at a few points: Chebyshev–Lobatto
//! interpolation on `[0, 1]`, for the measures of a rotation curve that has no closed form
//! (its acceleration and jerk, `metrics/rotation.rs`).
//!
//! A curve sampled at the [`NODES`] Chebyshev–Lobatto points of `[0, 1]` (both ends among
//! them) has one interpolating polynomial of degree `NODES - 1`. For an analytic curve, as a
//! key segment of the rotation spline is, that polynomial and its derivatives converge to the
//! curve's geometrically fast in the number of nodes (spectral accuracy), where differences of
//! equally spaced samples converge only as a power of the spacing and cannot reach a segment's
//! ends. [`Lobatto`] holds the matrices that map the node values to the polynomial's value and
//! first three derivatives at [`POINTS`] equally spaced points of `[0, 1]` (ends included), so
//! a segment's derivatives are a few small matrix products, and the weights of Simpson's rule
//! over those points for integrals.
//!
//! The matrices are built once, in f64, from the Chebyshev coefficients of each Lagrange basis
//! polynomial (the discrete orthogonality of `T_k` on the Lobatto points) and the three-term
//! recurrence of the `T_k`'s derivatives.

use std::sync::OnceLock;

/// Interpolation nodes per segment.
pub const NODES: usize = 16;

/// Equally spaced points per segment where the derivatives are evaluated: the ends and
/// every 32nd of the segment between.
pub const POINTS: usize = 33;

/// The derivatives the matrices give: the value and the first three.
pub const ORDERS: usize = 4;

/// [`POINTS`] rounded up to a whole number of 4-wide vectors: the length of the matrices'
/// rows (the padding's weights are 0).
pub const LANES: usize = POINTS.div_ceil(4) * 4;

/// The interpolation and evaluation rule on `[0, 1]`.
#[derive(Debug)]
pub struct Lobatto {
    /// The nodes, ascending from 0 to 1.
    pub nodes: [f64; NODES],
    /// `d[k][j][m]`: the weight of node `j`'s value in the `k`-th derivative (with respect
    /// to the fraction `s` of the segment) at point `m / (POINTS - 1)`, `k = 0..ORDERS`
    /// (`m < POINTS`; 0 beyond).
    pub d: [[[f64; LANES]; NODES]; ORDERS],
    /// Simpson's rule over the points: `∫₀¹ f ds ≈ Σ simpson[m] f(m / (POINTS - 1))`.
    pub simpson: [f64; POINTS],
}

impl Lobatto {
    /// The rule (built on first use).
    pub fn get() -> &'static Lobatto {
        static RULE: OnceLock<Lobatto> = OnceLock::new();
        RULE.get_or_init(Lobatto::build)
    }

    fn build() -> Lobatto {
        let m = (NODES - 1) as f64;
        // Node j at x_j = -cos(jπ/M) on [-1, 1], so s_j = (1 + x_j) / 2 ascends.
        let theta: Vec<f64> = (0..NODES)
            .map(|j| std::f64::consts::PI * (NODES - 1 - j) as f64 / m)
            .collect();
        let mut nodes = [0.0; NODES];
        for (n, t) in nodes.iter_mut().zip(&theta) {
            *n = 0.5 * (1.0 + t.cos());
        }
        // coef[k][j]: the k-th Chebyshev coefficient of the basis polynomial of node j,
        // `a_k = (2 / M) Σ'' f_j T_k(x_j)` (ends of the sum halved, and `a_0`, `a_M` halved).
        let mut coef = [[0.0; NODES]; NODES];
        for (k, row) in coef.iter_mut().enumerate() {
            for (j, c) in row.iter_mut().enumerate() {
                let end = |i: usize| if i == 0 || i == NODES - 1 { 0.5 } else { 1.0 };
                *c = 2.0 / m * end(j) * end(k) * (k as f64 * theta[j]).cos();
            }
        }
        let mut d = [[[0.0; LANES]; NODES]; ORDERS];
        for p in 0..POINTS {
            let x = 2.0 * p as f64 / (POINTS - 1) as f64 - 1.0;
            let t = derivatives_of_t(x);
            for (k, dk) in d.iter_mut().enumerate() {
                // d/ds = 2 d/dx.
                let scale = f64::powi(2.0, k as i32);
                for j in 0..NODES {
                    dk[j][p] = scale * (0..NODES).map(|n| t[k][n] * coef[n][j]).sum::<f64>();
                }
            }
        }
        let mut simpson = [0.0; POINTS];
        let h = 1.0 / (POINTS - 1) as f64;
        for (i, w) in simpson.iter_mut().enumerate() {
            let f = if i == 0 || i == POINTS - 1 {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            *w = f * h / 3.0;
        }
        Lobatto { nodes, d, simpson }
    }
}

/// `T_n^{(k)}(x)` for `n < NODES`, `k < ORDERS`, by the recurrence
/// `T_{n+1}^{(k)} = 2x T_n^{(k)} + 2k T_n^{(k-1)} - T_{n-1}^{(k)}`.
fn derivatives_of_t(x: f64) -> [[f64; NODES]; ORDERS] {
    let mut t = [[0.0; NODES]; ORDERS];
    for k in 0..ORDERS {
        for n in 0..NODES {
            t[k][n] = match n {
                0 => {
                    if k == 0 {
                        1.0
                    } else {
                        0.0
                    }
                }
                1 => match k {
                    0 => x,
                    1 => 1.0,
                    _ => 0.0,
                },
                _ => {
                    let lower = if k > 0 { t[k - 1][n - 1] } else { 0.0 };
                    2.0 * x * t[k][n - 1] + 2.0 * k as f64 * lower - t[k][n - 2]
                }
            };
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The value and derivatives at point `p` of `f` sampled at the nodes.
    fn apply(r: &Lobatto, f: impl Fn(f64) -> f64, k: usize, p: usize) -> f64 {
        (0..NODES).map(|j| r.d[k][j][p] * f(r.nodes[j])).sum()
    }

    #[test]
    fn the_nodes_are_the_lobatto_points_with_both_ends() {
        let r = Lobatto::get();
        assert_eq!(r.nodes[0], 0.0);
        assert!((r.nodes[NODES - 1] - 1.0).abs() < 1e-15);
        assert!(r.nodes.windows(2).all(|w| w[0] < w[1]));
        // Symmetric about 1/2.
        for j in 0..NODES {
            assert!((r.nodes[j] + r.nodes[NODES - 1 - j] - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn a_polynomial_of_lower_degree_is_differentiated_exactly() {
        // s^9 - 3 s^4 + s: its derivatives in closed form, to 1e-9 (the matrices' rounding,
        // amplified by the third derivative's ~NODES^6 / 2^3 growth).
        let r = Lobatto::get();
        let f = |s: f64| s.powi(9) - 3.0 * s.powi(4) + s;
        let want = |k: usize, s: f64| match k {
            0 => f(s),
            1 => 9.0 * s.powi(8) - 12.0 * s.powi(3) + 1.0,
            2 => 72.0 * s.powi(7) - 36.0 * s * s,
            _ => 504.0 * s.powi(6) - 72.0 * s,
        };
        for k in 0..ORDERS {
            for p in 0..POINTS {
                let s = p as f64 / (POINTS - 1) as f64;
                let (got, w) = (apply(r, f, k, p), want(k, s));
                assert!((got - w).abs() < 1e-9, "k {k} s {s}: {got} vs {w}");
            }
        }
    }

    #[test]
    fn an_analytic_curve_to_spectral_accuracy() {
        // sin(3 s + 0.2): a turn of 3 rad over the segment, the fastest a segment of the
        // spline's reaches in practice; value and three derivatives to 1e-8 relative of the
        // derivative's size (27).
        let r = Lobatto::get();
        let f = |s: f64| (3.0 * s + 0.2).sin();
        for p in 0..POINTS {
            let s = p as f64 / (POINTS - 1) as f64;
            let a = 3.0 * s + 0.2;
            let want = [a.sin(), 3.0 * a.cos(), -9.0 * a.sin(), -27.0 * a.cos()];
            for (k, w) in want.iter().enumerate() {
                let got = apply(r, f, k, p);
                assert!((got - w).abs() < 27.0 * 1e-8, "k {k} s {s}: {got} vs {w}");
            }
        }
    }

    #[test]
    fn simpson_integrates_a_cubic_exactly() {
        let r = Lobatto::get();
        let got: f64 = (0..POINTS)
            .map(|m| {
                let s = m as f64 / (POINTS - 1) as f64;
                r.simpson[m] * (4.0 * s * s * s - s + 2.0)
            })
            .sum();
        assert!((got - 2.5).abs() < 1e-14, "{got}");
    }
}
