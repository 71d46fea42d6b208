//! Derivatives of a smooth curve from its values at a few points: Chebyshev–Lobatto
//! interpolation on `[0, 1]`, for the measures of a rotation curve that has no closed form
//! (its acceleration and jerk, `metrics/rotation.rs`).
//!
//! A curve sampled at the `N` Chebyshev–Lobatto points of `[0, 1]` (both ends among them)
//! has one interpolating polynomial of degree `N - 1`. For an analytic curve, as a
//! key segment of the rotation spline is, that polynomial and its derivatives converge to the
//! curve's geometrically fast in the number of nodes (spectral accuracy), where differences of
//! equally spaced samples converge only as a power of the spacing and cannot reach a segment's
//! ends. [`Lobatto`] holds the matrices that map the node values to the polynomial's first
//! three derivatives at the nodes themselves, so a segment's derivatives are three small
//! matrix products, and the Clenshaw–Curtis weights of the nodes for integrals (the integral
//! of the interpolant, exact for polynomials of degree below `N`). Two rules are kept: the
//! [`coarse`] one for every segment, and the [`fine`] one for a segment whose coarse
//! interpolant's last coefficients show it does not resolve the curve (a fast spin).
//!
//! The matrices are built once, in f64, from the Chebyshev coefficients of each Lagrange basis
//! polynomial (the discrete orthogonality of `T_k` on the Lobatto points) and the three-term
//! recurrence of the `T_k`'s derivatives.

use std::sync::OnceLock;

/// Interpolation nodes of the [`coarse`] rule (a multiple of 4: the products run in 4-wide
/// vectors).
pub const NODES: usize = 12;

/// Interpolation nodes of the [`fine`] rule.
pub const FINE: usize = 24;

/// The derivatives the matrices give: the first three.
pub const ORDERS: usize = 3;

/// The interpolation, differentiation and integration rule on `[0, 1]`.
#[derive(Debug)]
pub struct Lobatto<const N: usize> {
    /// The nodes, ascending from 0 to 1.
    pub nodes: [f64; N],
    /// `d[k][j][m]`: the weight of node `j`'s value in the derivative of order `k + 1` (with
    /// respect to the fraction `s` of the segment) at node `m`.
    pub d: [[[f64; N]; N]; ORDERS],
    /// `∫₀¹ f ds ≈ Σ weights[j] f(nodes[j])`: the integral of the interpolant.
    pub weights: [f64; N],
    /// `by_node[j][k]`: the weight of node `j`'s value in the interpolant's coefficient of
    /// `T_k(2s - 1)` ([`clenshaw`] evaluates them).
    pub by_node: [[f64; N]; N],
}

/// The size of the interpolant's last two Chebyshev coefficients `a` (any component): the
/// order of its error, where the coefficients decay as an analytic curve's do.
pub fn tail<const N: usize>(a: &[[f64; 4]; N]) -> f64 {
    a.iter()
        .skip(N.saturating_sub(2))
        .flatten()
        .fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The interpolant with Chebyshev coefficients `a` (`a[k]` of `T_k(2s - 1)`, four components
/// each) at the fraction `s`, by Clenshaw's recurrence.
#[inline(always)]
pub fn clenshaw<const N: usize>(a: &[[f64; 4]; N], s: f64) -> [f64; 4] {
    let x2 = 2.0 * (2.0 * s - 1.0);
    let (mut b1, mut b2) = ([0.0; 4], [0.0; 4]);
    for ak in a[1..].iter().rev() {
        let mut b0 = [0.0; 4];
        for c in 0..4 {
            b0[c] = ak[c] + x2 * b1[c] - b2[c];
        }
        b2 = b1;
        b1 = b0;
    }
    let x = 2.0 * s - 1.0;
    let mut v = [0.0; 4];
    for c in 0..4 {
        v[c] = a[0][c] + x * b1[c] - b2[c];
    }
    v
}

/// The rule of [`NODES`] nodes (built on first use).
pub fn coarse() -> &'static Lobatto<NODES> {
    static RULE: OnceLock<Lobatto<NODES>> = OnceLock::new();
    RULE.get_or_init(Lobatto::build)
}

/// The rule of [`FINE`] nodes (built on first use).
pub fn fine() -> &'static Lobatto<FINE> {
    static RULE: OnceLock<Lobatto<FINE>> = OnceLock::new();
    RULE.get_or_init(Lobatto::build)
}

impl<const N: usize> Lobatto<N> {
    fn build() -> Lobatto<N> {
        let m = (N - 1) as f64;
        // Node j at x_j = -cos(jπ/M) on [-1, 1], so s_j = (1 + x_j) / 2 ascends.
        let theta: Vec<f64> = (0..N)
            .map(|j| std::f64::consts::PI * (N - 1 - j) as f64 / m)
            .collect();
        let mut nodes = [0.0; N];
        for (n, t) in nodes.iter_mut().zip(&theta) {
            *n = 0.5 * (1.0 + t.cos());
        }
        // coef[k][j]: the k-th Chebyshev coefficient of the basis polynomial of node j,
        // `a_k = (2 / M) Σ'' f_j T_k(x_j)` (ends of the sum halved, and `a_0`, `a_M` halved).
        let mut coef = [[0.0; N]; N];
        for (k, row) in coef.iter_mut().enumerate() {
            for (j, c) in row.iter_mut().enumerate() {
                let end = |i: usize| if i == 0 || i == N - 1 { 0.5 } else { 1.0 };
                *c = 2.0 / m * end(j) * end(k) * (k as f64 * theta[j]).cos();
            }
        }
        let mut d = [[[0.0; N]; N]; ORDERS];
        for (p, &s) in nodes.iter().enumerate() {
            let t = derivatives_of_t::<N>(2.0 * s - 1.0);
            for (k, dk) in d.iter_mut().enumerate() {
                // d/ds = 2 d/dx.
                let scale = f64::powi(2.0, k as i32 + 1);
                for (j, dj) in dk.iter_mut().enumerate() {
                    dj[p] = scale * (0..N).map(|n| t[k + 1][n] * coef[n][j]).sum::<f64>();
                }
            }
        }
        // ∫₀¹ T_n(2s - 1) ds = 1 / (1 - n²) for even n, 0 for odd.
        let mut weights = [0.0; N];
        for (j, w) in weights.iter_mut().enumerate() {
            *w = (0..N)
                .step_by(2)
                .map(|n| coef[n][j] / (1.0 - (n * n) as f64))
                .sum();
        }
        let mut by_node = [[0.0; N]; N];
        for (k, row) in coef.iter().enumerate() {
            for (j, &w) in row.iter().enumerate() {
                by_node[j][k] = w;
            }
        }
        Lobatto {
            nodes,
            d,
            weights,
            by_node,
        }
    }
}

/// `T_n^{(k)}(x)` for `n < N`, `k <= ORDERS`, by the recurrence
/// `T_{n+1}^{(k)} = 2x T_n^{(k)} + 2k T_n^{(k-1)} - T_{n-1}^{(k)}`.
fn derivatives_of_t<const N: usize>(x: f64) -> [[f64; N]; ORDERS + 1] {
    let mut t = [[0.0; N]; ORDERS + 1];
    for k in 0..=ORDERS {
        for n in 0..N {
            t[k][n] = match (n, k) {
                (0, 0) => 1.0,
                (0, _) => 0.0,
                (1, 0) => x,
                (1, 1) => 1.0,
                (1, _) => 0.0,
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

    /// Derivative `k + 1` at node `m` of `f` sampled at the nodes.
    fn apply<const N: usize>(r: &Lobatto<N>, f: impl Fn(f64) -> f64, k: usize, m: usize) -> f64 {
        (0..N).map(|j| r.d[k][j][m] * f(r.nodes[j])).sum()
    }

    #[test]
    fn the_nodes_are_the_lobatto_points_with_both_ends() {
        let r = coarse();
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
        // amplified by the third derivative's growth with the degree).
        let r = coarse();
        let f = |s: f64| s.powi(9) - 3.0 * s.powi(4) + s;
        let want = |k: usize, s: f64| match k {
            0 => 9.0 * s.powi(8) - 12.0 * s.powi(3) + 1.0,
            1 => 72.0 * s.powi(7) - 36.0 * s * s,
            _ => 504.0 * s.powi(6) - 72.0 * s,
        };
        for k in 0..ORDERS {
            for (m, &s) in r.nodes.iter().enumerate() {
                let (got, w) = (apply(r, f, k, m), want(k, s));
                assert!((got - w).abs() < 1e-9, "k {k} s {s}: {got} vs {w}");
            }
        }
    }

    /// The derivatives of `sin(w s + 0.2)` at the nodes of `r`, to `tol` relative of the
    /// third derivative's size.
    fn differentiates_a_turn<const N: usize>(r: &Lobatto<N>, w: f64, tol: f64) {
        let f = |s: f64| (w * s + 0.2).sin();
        for (m, &s) in r.nodes.iter().enumerate() {
            let a = w * s + 0.2;
            let want = [w * a.cos(), -w * w * a.sin(), -w * w * w * a.cos()];
            for (k, want) in want.iter().enumerate() {
                let got = apply(r, f, k, m);
                assert!(
                    (got - want).abs() < tol * w.powi(3),
                    "{N} k {k} s {s}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn an_analytic_curve_to_spectral_accuracy() {
        // A turn of 1 rad over the segment (more than a key segment of a real clip turns)
        // by the coarse rule, and of 3 rad (a fast spin, which the coarse rule leaves to the
        // fine one) by the fine rule: three derivatives to 1e-8.
        differentiates_a_turn(coarse(), 1.0, 1e-8);
        differentiates_a_turn(fine(), 3.0, 1e-8);
    }

    /// The interpolant of `r` through four components of a turn of `w` rad, against the
    /// curve at 101 points between the nodes.
    fn reproduces_a_turn<const N: usize>(r: &Lobatto<N>, w: f64, tol: f64) {
        let f = |s: f64| {
            let a = w * s + 0.2;
            [a.sin(), a.cos(), (0.5 * a).sin(), s * s]
        };
        let mut a = [[0.0; 4]; N];
        for (k, ak) in a.iter_mut().enumerate() {
            for j in 0..N {
                let v = f(r.nodes[j]);
                for c in 0..4 {
                    ak[c] += r.by_node[j][k] * v[c];
                }
            }
        }
        for i in 0..=100 {
            let s = i as f64 / 100.0;
            let (got, want) = (clenshaw(&a, s), f(s));
            for c in 0..4 {
                assert!(
                    (got[c] - want[c]).abs() < tol,
                    "{N} {s} {c}: {got:?} {want:?}"
                );
            }
        }
    }

    #[test]
    fn the_coefficients_reproduce_the_curve_between_the_nodes() {
        reproduces_a_turn(coarse(), 1.0, 1e-13);
        reproduces_a_turn(fine(), 3.0, 1e-13);
    }

    /// The weights of `r` integrate a polynomial of degree `N - 1` exactly and an analytic
    /// function to 1e-11.
    fn integrates<const N: usize>(r: &Lobatto<N>) {
        let integral = |f: &dyn Fn(f64) -> f64| -> f64 {
            r.weights.iter().zip(&r.nodes).map(|(w, &s)| w * f(s)).sum()
        };
        let top = N as i32 - 1;
        let got = integral(&|s| s.powi(top) - 2.0 * s.powi(6) + 1.0);
        let want = 1.0 / N as f64 - 2.0 / 7.0 + 1.0;
        assert!((got - want).abs() < 1e-14, "{N}: {got} vs {want}");
        let got = integral(&|s| (3.0 * s).exp());
        let want = ((3.0f64).exp() - 1.0) / 3.0;
        assert!((got - want).abs() < 1e-11 * want, "{N}: {got} vs {want}");
    }

    #[test]
    fn the_weights_integrate_the_interpolant() {
        integrates(coarse());
        integrates(fine());
    }
}
