//! Rotations as angles a person can read: unit quaternions to continuous Euler angles.
//!
//! # Convention
//!
//! The angles are **Euler XYZ, extrinsic**, in degrees — Blender's default "XYZ Euler"
//! rotation mode. With column vectors and the quaternion's rotation matrix `R`,
//!
//! ```text
//! R = Rz(z) · Ry(y) · Rx(x)
//! ```
//!
//! so a vector is rotated first about the parent's (fixed) X axis by `x`, then about the
//! fixed Y axis by `y`, then about the fixed Z axis by `z`. The same rotation read as
//! intrinsic angles is Z, then the new Y', then the new X'' (intrinsic Z-Y'-X''). Positive
//! angles turn counter-clockwise looking down the axis towards the origin (right-handed,
//! as glTF). Quaternions are glTF's `x y z w` order; they need not be normalized (they are
//! normalized in f64 here), and `q` and `-q` give the same angles.
//!
//! # Branches and continuity
//!
//! Every rotation has two equivalent angle triples, `(x, y, z)` and `(x + 180, 180 - y,
//! z + 180)`, and each angle may move by any multiple of 360°. [`quat_to_euler_xyz`] picks
//! the canonical one (`y` in [-90, 90], `x` and `z` in [-180, 180]). A plot needs curves
//! without jumps instead, so [`quat_to_euler_xyz_near`] picks, among all equivalent
//! triples, the one nearest a hint (the previous sample), and [`euler_xyz_continuous`]
//! chains that along a series: a spin about Z past 180° keeps climbing to 360° and beyond,
//! and a turn about Y past 90° keeps climbing instead of folding back.
//!
//! At gimbal lock (`y = ±90°`, where `cos y < 1e-8`) only `x - z` (at +90°) or `x + z`
//! (at -90°) is determined. The canonical triple then sets `x = 0`; the hinted one splits
//! the needed change evenly between `x` and `z` (the least-squares nearest triple to the
//! hint), so the curves pass through the lock without a spike.

/// `cos y` below which the rotation is treated as gimbal-locked: about `sqrt(f64::EPSILON)`,
/// where the locked and the regular formulas have comparable rounding error (~1e-8 rad).
const LOCK_COS: f64 = 1e-8;

/// A quaternion taken apart into its rotation's angles (radians inside, degrees out).
#[derive(Debug, Clone, Copy)]
enum Decomposed {
    /// Away from gimbal lock: one triple (plus its branch twin).
    Regular { x: f64, y: f64, z: f64 },
    /// `y ≈ +90°`: `x - z = d`. Or `y ≈ -90°`: `x + z = d`. All in degrees.
    Locked { y: f64, plus: bool, d: f64 },
}

/// Decompose `q = [x, y, z, w]`; `None` when it is not finite or has no length.
fn decompose(q: [f64; 4]) -> Option<Decomposed> {
    let [qx, qy, qz, qw] = q;
    let n = (qx * qx + qy * qy + qz * qz + qw * qw).sqrt();
    if !n.is_finite() || n < 1e-150 {
        return None;
    }
    let (x, y, z, w) = (qx / n, qy / n, qz / n, qw / n);
    // The rotation matrix entries that R = Rz·Ry·Rx needs.
    let r00 = 1.0 - 2.0 * (y * y + z * z);
    let r10 = 2.0 * (x * y + w * z);
    let r20 = 2.0 * (x * z - w * y);
    let r21 = 2.0 * (y * z + w * x);
    let r22 = 1.0 - 2.0 * (x * x + y * y);
    let r01 = 2.0 * (x * y - w * z);
    let r11 = 1.0 - 2.0 * (x * x + z * z);
    // R20 = -sin y, R00 = cos y cos z, R10 = cos y sin z.
    let cy = r00.hypot(r10);
    let ay = (-r20).atan2(cy).to_degrees();
    if cy < LOCK_COS {
        // y = +90: row 0 = [0, sin(x-z), cos(x-z)], row 1 = [0, cos(x-z), -sin(x-z)].
        // y = -90: row 0 = [0, -sin(x+z), -cos(x+z)], row 1 = [0, cos(x+z), -sin(x+z)].
        let plus = -r20 > 0.0;
        let d = if plus {
            r01.atan2(r11)
        } else {
            (-r01).atan2(r11)
        };
        return Some(Decomposed::Locked {
            y: ay,
            plus,
            d: d.to_degrees(),
        });
    }
    Some(Decomposed::Regular {
        x: r21.atan2(r22).to_degrees(),
        y: ay,
        z: r10.atan2(r00).to_degrees(),
    })
}

/// `angle + 360·k` for the whole `k` that brings it nearest `hint` (degrees). Returns
/// `angle` unchanged when either is not finite.
pub fn unwrap_near(angle: f64, hint: f64) -> f64 {
    if !angle.is_finite() || !hint.is_finite() {
        return angle;
    }
    let k = ((angle - hint) / 360.0).round();
    angle - 360.0 * k
}

/// Make one angle series (degrees) continuous in place: each value moves by a multiple
/// of 360° to be nearest the previous finite value. Non-finite values are left as they are
/// and skipped.
pub fn unwrap_degrees(angles: &mut [f64]) {
    let mut prev: Option<f64> = None;
    for a in angles.iter_mut() {
        if !a.is_finite() {
            continue;
        }
        if let Some(p) = prev {
            *a = unwrap_near(*a, p);
        }
        prev = Some(*a);
    }
}

/// The canonical Euler XYZ (extrinsic) angles of quaternion `q = [x, y, z, w]`, in degrees:
/// `y` in [-90, 90], `x` and `z` in [-180, 180], `x = 0` at gimbal lock. See the module
/// documentation for the convention. `[NaN; 3]` when `q` is not finite or is zero.
pub fn quat_to_euler_xyz(q: [f64; 4]) -> [f64; 3] {
    match decompose(q) {
        None => [f64::NAN; 3],
        Some(Decomposed::Regular { x, y, z }) => [x, y, z],
        Some(Decomposed::Locked { y, plus, d }) => {
            // x = 0: z = -d at +90 (x - z = d), z = d at -90 (x + z = d).
            [0.0, y, if plus { -d } else { d }]
        }
    }
}

/// The Euler XYZ (extrinsic) angles of `q`, in degrees, among all equivalent triples (both
/// branches, any multiple of 360° per angle, the free split at gimbal lock) the one nearest
/// `hint` (least squares). Falls back to [`quat_to_euler_xyz`] when `hint` is not finite;
/// `[NaN; 3]` when `q` is not finite or is zero.
pub fn quat_to_euler_xyz_near(q: [f64; 4], hint: [f64; 3]) -> [f64; 3] {
    if hint.iter().any(|h| !h.is_finite()) {
        return quat_to_euler_xyz(q);
    }
    let [hx, hy, hz] = hint;
    match decompose(q) {
        None => [f64::NAN; 3],
        Some(Decomposed::Regular { x, y, z }) => {
            let a = [unwrap_near(x, hx), unwrap_near(y, hy), unwrap_near(z, hz)];
            let b = [
                unwrap_near(x + 180.0, hx),
                unwrap_near(180.0 - y, hy),
                unwrap_near(z + 180.0, hz),
            ];
            if distance2(b, hint) < distance2(a, hint) {
                b
            } else {
                a
            }
        }
        Some(Decomposed::Locked { y, plus, d }) => {
            // Both branches give the same family: y = ±90 and x ∓ z = d (mod 360). The
            // nearest member moves x and z by equal and opposite (at +90) or equal (at
            // -90) amounts.
            let y = unwrap_near(y, hy);
            if plus {
                let e = unwrap_near(d - (hx - hz), 0.0);
                [hx + e / 2.0, y, hz - e / 2.0]
            } else {
                let e = unwrap_near(d - (hx + hz), 0.0);
                [hx + e / 2.0, y, hz + e / 2.0]
            }
        }
    }
}

/// Squared Euclidean distance of two triples.
fn distance2(a: [f64; 3], b: [f64; 3]) -> f64 {
    a.iter().zip(b.iter()).map(|(p, q)| (p - q) * (p - q)).sum()
}

/// Continuous Euler XYZ (extrinsic) angles in degrees along a series of quaternions: the
/// first finite one canonical (or nearest `seed`, when given), each next one the triple
/// nearest the previous finite result. Non-finite or zero quaternions give `[NaN; 3]` and
/// do not break the chain.
pub fn euler_xyz_continuous(quats: &[[f64; 4]], seed: Option<[f64; 3]>) -> Vec<[f64; 3]> {
    let mut prev = seed;
    quats
        .iter()
        .map(|&q| {
            let e = match prev {
                Some(h) => quat_to_euler_xyz_near(q, h),
                None => quat_to_euler_xyz(q),
            };
            if e.iter().all(|a| a.is_finite()) {
                prev = Some(e);
            }
            e
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hamilton product, `[x, y, z, w]`.
    fn mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
        let [ax, ay, az, aw] = a;
        let [bx, by, bz, bw] = b;
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ]
    }

    /// Rotation by `deg` about unit axis `axis`.
    fn axis_angle(axis: [f64; 3], deg: f64) -> [f64; 4] {
        let h = deg.to_radians() / 2.0;
        let s = h.sin();
        [axis[0] * s, axis[1] * s, axis[2] * s, h.cos()]
    }

    /// The quaternion of extrinsic XYZ angles: Rz · Ry · Rx.
    fn from_euler(e: [f64; 3]) -> [f64; 4] {
        let qx = axis_angle([1.0, 0.0, 0.0], e[0]);
        let qy = axis_angle([0.0, 1.0, 0.0], e[1]);
        let qz = axis_angle([0.0, 0.0, 1.0], e[2]);
        mul(qz, mul(qy, qx))
    }

    /// Same rotation: `a` and `b` equal up to sign.
    fn same_rotation(a: [f64; 4], b: [f64; 4], tol: f64) -> bool {
        let dot: f64 = a.iter().zip(b.iter()).map(|(p, q)| p * q).sum();
        (dot.abs() - 1.0).abs() < tol
    }

    fn assert_close(got: [f64; 3], want: [f64; 3]) {
        for i in 0..3 {
            assert!(
                (got[i] - want[i]).abs() < 1e-9,
                "component {i}: got {got:?}, want {want:?}"
            );
        }
    }

    #[test]
    fn quarter_turns_about_each_axis() {
        assert_close(
            quat_to_euler_xyz(axis_angle([1.0, 0.0, 0.0], 90.0)),
            [90.0, 0.0, 0.0],
        );
        assert_close(
            quat_to_euler_xyz(axis_angle([0.0, 1.0, 0.0], 90.0)),
            [0.0, 90.0, 0.0],
        );
        assert_close(
            quat_to_euler_xyz(axis_angle([0.0, 0.0, 1.0], 90.0)),
            [0.0, 0.0, 90.0],
        );
        assert_close(
            quat_to_euler_xyz(axis_angle([0.0, 0.0, 1.0], -90.0)),
            [0.0, 0.0, -90.0],
        );
        assert_close(quat_to_euler_xyz([0.0, 0.0, 0.0, 1.0]), [0.0, 0.0, 0.0]);
    }

    #[test]
    fn combination_gives_its_angles() {
        // Built as Rz(60)·Ry(45)·Rx(30) by quaternion products, independently of the code.
        assert_close(
            quat_to_euler_xyz(from_euler([30.0, 45.0, 60.0])),
            [30.0, 45.0, 60.0],
        );
        assert_close(
            quat_to_euler_xyz(from_euler([-120.0, -10.0, 170.0])),
            [-120.0, -10.0, 170.0],
        );
        // A known closed form: 120° about (1,1,1)/√3 maps x→y→z→x, i.e. Rz(90)·Rx(90).
        let s = 1.0 / 3f64.sqrt();
        assert_close(
            quat_to_euler_xyz(axis_angle([s, s, s], 120.0)),
            [90.0, 0.0, 90.0],
        );
    }

    #[test]
    fn glam_agrees_on_the_convention() {
        // glam's EulerRot::ZYX is Qz(a)·Qy(b)·Qx(c): the same matrix product.
        let q = glam::DQuat::from_euler(
            glam::EulerRot::ZYX,
            25f64.to_radians(),
            -35f64.to_radians(),
            70f64.to_radians(),
        );
        assert_close(quat_to_euler_xyz([q.x, q.y, q.z, q.w]), [70.0, -35.0, 25.0]);
    }

    #[test]
    fn negated_and_unnormalized_quaternions_give_the_same_angles() {
        let q = from_euler([10.0, 20.0, 30.0]);
        let neg = q.map(|c| -c);
        let big = q.map(|c| 3.5 * c);
        assert_close(quat_to_euler_xyz(neg), [10.0, 20.0, 30.0]);
        assert_close(quat_to_euler_xyz(big), [10.0, 20.0, 30.0]);
    }

    #[test]
    fn round_trip_everywhere_including_gimbal_lock() {
        let mut n = 0;
        for ix in -4..=4 {
            for iy in -4..=4 {
                for iz in -4..=4 {
                    let e = [ix as f64 * 45.0, iy as f64 * 22.5, iz as f64 * 45.0 + 7.0];
                    let q = from_euler(e);
                    let c = quat_to_euler_xyz(q);
                    assert!(same_rotation(from_euler(c), q, 1e-12), "{e:?} -> {c:?}");
                    assert!((-90.0..=90.0).contains(&c[1]));
                    let hint = [e[0] + 3.0, e[1] - 2.0, e[2] + 1.0];
                    let near = quat_to_euler_xyz_near(q, hint);
                    assert!(same_rotation(from_euler(near), q, 1e-12));
                    n += 1;
                }
            }
        }
        assert_eq!(n, 729);
    }

    #[test]
    fn gimbal_lock_keeps_the_determined_sum() {
        // y = +90: only x - z is known. Canonical puts x = 0.
        let q = from_euler([10.0, 90.0, 30.0]);
        assert_close(quat_to_euler_xyz(q), [0.0, 90.0, 20.0]);
        // The hinted one splits the difference from the hint evenly.
        assert_close(
            quat_to_euler_xyz_near(q, [12.0, 80.0, 30.0]),
            [11.0, 90.0, 31.0],
        );
        // y = -90: only x + z is known.
        let q = from_euler([10.0, -90.0, 30.0]);
        assert_close(quat_to_euler_xyz(q), [0.0, -90.0, 40.0]);
        assert_close(
            quat_to_euler_xyz_near(q, [10.0, -80.0, 32.0]),
            [9.0, -90.0, 31.0],
        );
    }

    #[test]
    fn spin_about_z_past_180_is_continuous() {
        let quats: Vec<[f64; 4]> = (0..=72)
            .map(|i| axis_angle([0.0, 0.0, 1.0], i as f64 * 10.0))
            .collect();
        let e = euler_xyz_continuous(&quats, None);
        assert_eq!(e.len(), 73);
        for w in e.windows(2) {
            for c in 0..3 {
                assert!(
                    (w[1][c] - w[0][c]).abs() <= 180.0,
                    "{:?} -> {:?}",
                    w[0],
                    w[1]
                );
            }
            assert!((w[1][2] - w[0][2] - 10.0).abs() < 1e-9);
        }
        assert!((e[72][2] - 720.0).abs() < 1e-9, "{:?}", e[72]);
        assert!(e.iter().all(|a| a[0].abs() < 1e-9 && a[1].abs() < 1e-9));
    }

    #[test]
    fn turn_about_y_past_90_keeps_climbing() {
        // The canonical angles fold back at 90 (and flip x and z by 180); the continuous
        // ones go on through the lock to 180.
        let quats: Vec<[f64; 4]> = (0..=36)
            .map(|i| axis_angle([0.0, 1.0, 0.0], i as f64 * 5.0))
            .collect();
        let e = euler_xyz_continuous(&quats, None);
        for (i, a) in e.iter().enumerate() {
            assert_close(*a, [0.0, i as f64 * 5.0, 0.0]);
        }
        // And a wobbly path through the lock has no jump either.
        let quats: Vec<[f64; 4]> = (0..=40)
            .map(|i| {
                let t = i as f64 / 40.0;
                from_euler([20.0 * t, 70.0 + 40.0 * t, -15.0 * t])
            })
            .collect();
        let e = euler_xyz_continuous(&quats, None);
        for (w, q) in e.windows(2).zip(quats.iter().skip(1)) {
            for c in 0..3 {
                assert!((w[1][c] - w[0][c]).abs() < 10.0, "{:?} -> {:?}", w[0], w[1]);
            }
            assert!(same_rotation(from_euler(w[1]), *q, 1e-12));
        }
    }

    #[test]
    fn bad_quaternions_give_nan_and_do_not_break_the_chain() {
        assert!(quat_to_euler_xyz([0.0; 4]).iter().all(|a| a.is_nan()));
        assert!(quat_to_euler_xyz([f64::NAN, 0.0, 0.0, 1.0])
            .iter()
            .all(|a| a.is_nan()));
        let quats = [
            axis_angle([0.0, 0.0, 1.0], 170.0),
            [f64::INFINITY, 0.0, 0.0, 0.0],
            axis_angle([0.0, 0.0, 1.0], 190.0),
        ];
        let e = euler_xyz_continuous(&quats, None);
        assert!(e[1][2].is_nan());
        assert!((e[2][2] - 190.0).abs() < 1e-9);
    }

    #[test]
    fn unwrap_degrees_adds_whole_turns() {
        let mut a = [170.0, -170.0, f64::NAN, -150.0, 179.0, -179.0];
        unwrap_degrees(&mut a);
        assert_eq!(a[0], 170.0);
        assert_eq!(a[1], 190.0);
        assert!(a[2].is_nan());
        assert_eq!(a[3], 210.0);
        assert_eq!(a[4], 179.0);
        assert_eq!(a[5], 181.0);
        assert_eq!(unwrap_near(725.0, 0.0), 5.0);
        assert!(unwrap_near(f64::NAN, 0.0).is_nan());
    }
}
