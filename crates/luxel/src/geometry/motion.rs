//! Motion: an object's placement as keyframes in time (the `t` of the
//! rendering equation). Between keys, translation and scale are
//! interpolated linearly and rotation by quaternion slerp; before the
//! first key and after the last the object stays put.
//!
//! ```toml
//! transform = [
//!   { time = 0, translate = [0, 0, 0] },
//!   { time = 1, translate = [1, 0, 0], rotate = [0, 90, 0] },
//! ]
//! ```
//!
//! Each key takes `scale`, `rotate` and `translate` as a single
//! `transform` does (applied in that order), and a `time` in seconds.

use super::{Aabb, Transform};
use crate::math::{sin_cos_turns, Mat4, Ray, Vec3};
use glam::{DQuat, EulerRot};

/// A point or direction given at keyframes, linear between them and held
/// before the first and after the last: a camera's `position` and
/// `look_at`, a light's `position` or `direction`.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    keys: Vec<(f64, Vec3)>,
}

impl Track {
    /// The track through `keys` (time, value); `None` unless there are two
    /// or more in strictly increasing time.
    #[must_use]
    pub fn new(keys: Vec<(f64, Vec3)>) -> Option<Self> {
        (keys.len() >= 2 && keys.windows(2).all(|w| w[1].0 > w[0].0)).then_some(Self { keys })
    }

    /// The keys.
    #[must_use]
    pub fn keys(&self) -> &[(f64, Vec3)] {
        &self.keys
    }

    /// The value at `time`.
    #[inline]
    #[must_use]
    pub fn at(&self, time: f64) -> Vec3 {
        let k = &self.keys;
        let i = k.partition_point(|key| key.0 <= time);
        if i == 0 {
            return k[0].1;
        }
        if i == k.len() {
            return k[i - 1].1;
        }
        let ((t0, a), (t1, b)) = (k[i - 1], k[i]);
        a.lerp(b, (time - t0) / (t1 - t0))
    }
}

/// The placement at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Keyframe {
    /// Seconds.
    pub time: f64,
    /// Scale per axis.
    pub scale: Vec3,
    /// Rotation (`Rz · Ry · Rx` of the key's `rotate` angles).
    pub rotation: DQuat,
    /// Translation, metres.
    pub translate: Vec3,
}

impl Keyframe {
    /// A key from a file's scale, rotation angles (degrees) and translation.
    #[must_use]
    pub fn from_srt(time: f64, scale: Vec3, rotate_deg: Vec3, translate: Vec3) -> Self {
        let r = rotate_deg * (std::f64::consts::PI / 180.0);
        Self { time, scale, rotation: DQuat::from_euler(EulerRot::ZYX, r.z, r.y, r.x), translate }
    }

    fn matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translate)
    }

    /// A world-space ray in object space: `S⁻¹ R⁻¹ (x − T)`, without a
    /// matrix inverse (the parameter `t` means the same point in both).
    #[inline]
    #[must_use]
    pub fn ray_to_object(&self, ray: &Ray) -> Ray {
        let r = self.rotation.conjugate();
        Ray::new(r * (ray.origin - self.translate) / self.scale, r * ray.dir / self.scale).at_time(ray.time)
    }

    /// An object-space point in world space: `R S p + T`.
    #[inline]
    #[must_use]
    pub fn point_to_world(&self, p: Vec3) -> Vec3 {
        self.vector_to_world(p) + self.translate
    }

    /// An object-space vector (a direction of travel) in world space: `R S v`.
    #[inline]
    #[must_use]
    pub fn vector_to_world(&self, v: Vec3) -> Vec3 {
        self.rotation * (v * self.scale)
    }

    /// An object-space normal in world space (unit length): `R S⁻¹ n`.
    #[inline]
    #[must_use]
    pub fn normal_to_world(&self, n: Vec3) -> Vec3 {
        (self.rotation * (n / self.scale)).normalize()
    }
}

/// Keyframes, in increasing time (at least two).
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// Each rotation on its predecessor's hemisphere.
    keys: Vec<Keyframe>,
    /// Per pair of keys, the slerp's angle θ and 1 / sin θ (0 where the
    /// rotations are so close that the lerp, normalised, is used).
    arcs: Vec<(f64, f64)>,
}

impl Motion {
    /// The motion through `keys`; `None` unless there are two or more,
    /// in strictly increasing time, each one invertible.
    #[must_use]
    pub fn new(mut keys: Vec<Keyframe>) -> Option<Self> {
        let ok = keys.len() >= 2 && keys.windows(2).all(|w| w[1].time > w[0].time) && keys.iter().all(|k| Transform::from_matrix(k.matrix()).is_some());
        if !ok {
            return None;
        }
        // Each rotation on its predecessor's hemisphere (q and −q are the
        // same rotation), so that each turn takes the short way.
        for i in 1..keys.len() {
            if keys[i - 1].rotation.dot(keys[i].rotation) < 0.0 {
                keys[i].rotation = -keys[i].rotation;
            }
        }
        let arcs = keys
            .windows(2)
            .map(|w| {
                let d = w[0].rotation.dot(w[1].rotation).min(1.0);
                if d > 0.9995 { (0.0, 0.0) } else { (d.acos(), 1.0 / d.acos().sin()) }
            })
            .collect();
        Some(Self { keys, arcs })
    }

    /// The keys.
    #[must_use]
    pub fn keys(&self) -> &[Keyframe] {
        &self.keys
    }

    /// The placement at `time`, interpolated between its keys (the first
    /// key's where interpolation passes through a zero scale).
    #[inline]
    #[must_use]
    pub fn at(&self, time: f64) -> Keyframe {
        let k = &self.keys;
        let i = k.partition_point(|key| key.time <= time);
        if i == 0 {
            return k[0];
        }
        if i == k.len() {
            return k[i - 1];
        }
        let (a, b) = (&k[i - 1], &k[i]);
        let f = (time - a.time) / (b.time - a.time);
        let scale = a.scale.lerp(b.scale, f);
        if scale.x * scale.y * scale.z == 0.0 {
            return k[0];
        }
        let rb = b.rotation;
        let rotation = match self.arcs[i - 1] {
            // (The sines by `sin_cos_turns`'s polynomials: libm's `sin` was a
            // third of this function's time.)
            (theta, inv_sin) if inv_sin > 0.0 => {
                let turns = theta * (0.5 * std::f64::consts::FRAC_1_PI);
                a.rotation * (sin_cos_turns((1.0 - f) * turns).0 * inv_sin) + rb * (sin_cos_turns(f * turns).0 * inv_sin)
            }
            _ => a.rotation.lerp(rb, f).normalize(),
        };
        Keyframe { time, scale, rotation, translate: a.translate.lerp(b.translate, f) }
    }

    /// A box holding the object at every instant, from its object-space
    /// box: it stays within `r · s` of its translation (r the box's
    /// farthest corner from the object's origin, s the largest scale of
    /// any key; rotation moves no point farther), and the translation
    /// stays within the box of its keys.
    #[must_use]
    pub fn bounds(&self, object: &Aabb) -> Aabb {
        let (lo, hi) = (Vec3::from(object.min.map(f64::from)), Vec3::from(object.max.map(f64::from)));
        let r = lo.abs().max(hi.abs()).length();
        let s = self.keys.iter().map(|k| k.scale.abs().max_element()).fold(0.0, f64::max);
        let reach = Vec3::splat(r * s * (1.0 + 1e-9));
        let corners: Vec<Vec3> = self.keys.iter().flat_map(|k| [k.translate - reach, k.translate + reach]).collect();
        Aabb::from_points(&corners)
    }

    /// The world-from-object matrix at `time`.
    #[must_use]
    pub fn matrix_at(&self, time: f64) -> Mat4 {
        self.at(time).matrix()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_a_key_the_placement_is_the_keys() {
        let keys = vec![
            Keyframe::from_srt(0.0, Vec3::ONE, Vec3::ZERO, Vec3::ZERO),
            Keyframe::from_srt(0.5, Vec3::new(1.0, 2.0, 1.0), Vec3::new(10.0, 45.0, -30.0), Vec3::new(1.0, 2.0, 3.0)),
            Keyframe::from_srt(2.0, Vec3::splat(0.5), Vec3::new(0.0, 170.0, 0.0), Vec3::new(-1.0, 0.0, 0.0)),
        ];
        let m = Motion::new(keys).unwrap();
        // A key's matrix is what a single `transform` with its values gives.
        let srt = Transform::from_srt(Vec3::new(1.0, 2.0, 1.0), Vec3::new(10.0, 45.0, -30.0), Vec3::new(1.0, 2.0, 3.0)).unwrap();
        assert!(m.matrix_at(0.5).abs_diff_eq(srt.world_from_object, 1e-12));
        assert!(m.matrix_at(0.0).abs_diff_eq(Mat4::IDENTITY, 1e-12));
        // Before the first key and after the last, the ends.
        assert_eq!(m.matrix_at(-1.0), m.matrix_at(0.0));
        assert_eq!(m.matrix_at(9.0), m.matrix_at(2.0));
    }

    #[test]
    fn between_keys_translation_is_linear_and_rotation_constant_speed() {
        let m = Motion::new(vec![Keyframe::from_srt(0.0, Vec3::ONE, Vec3::ZERO, Vec3::ZERO), Keyframe::from_srt(1.0, Vec3::ONE, Vec3::new(0.0, 0.0, 90.0), Vec3::new(2.0, 0.0, 0.0))]).unwrap();
        let p = m.matrix_at(0.25).transform_point3(Vec3::ZERO);
        assert!((p - Vec3::new(0.5, 0.0, 0.0)).length() < 1e-12);
        let x = m.matrix_at(0.5).transform_vector3(Vec3::X);
        let angle = x.y.atan2(x.x).to_degrees();
        assert!((angle - 45.0).abs() < 1e-9, "{angle}");
        // The slerp is glam's, the short way round.
        for (a, b) in [(Vec3::ZERO, Vec3::new(0.0, 0.0, 270.0)), (Vec3::new(10.0, 20.0, 30.0), Vec3::new(-40.0, 100.0, 5.0)), (Vec3::ZERO, Vec3::new(0.0, 0.01, 0.0))] {
            let (ka, kb) = (Keyframe::from_srt(0.0, Vec3::ONE, a, Vec3::ZERO), Keyframe::from_srt(1.0, Vec3::ONE, b, Vec3::ZERO));
            let m = Motion::new(vec![ka, kb]).unwrap();
            for f in [0.1, 0.5, 0.9] {
                let (ours, glams) = (m.at(f).rotation, ka.rotation.slerp(kb.rotation, f));
                assert!(ours.dot(glams).abs() > 1.0 - 1e-12, "{a} → {b} at {f}: {ours} vs {glams}");
            }
        }
        assert!(Motion::new(vec![Keyframe::from_srt(1.0, Vec3::ONE, Vec3::ZERO, Vec3::ZERO)]).is_none());
        // The ray in object space and the normal in world space are the matrices'.
        let at = m.at(0.3);
        let xf = Transform::from_matrix(at.matrix()).unwrap();
        let ray = Ray::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(-0.3, 0.2, -1.0));
        let (a, b) = (at.ray_to_object(&ray), xf.ray_to_object(&ray));
        assert!((a.origin - b.origin).length() < 1e-12 && (a.dir - b.dir).length() < 1e-12);
        assert!((at.normal_to_world(Vec3::new(0.2, 0.9, 0.1)) - xf.normal_to_world(Vec3::new(0.2, 0.9, 0.1))).length() < 1e-12);
    }

    #[test]
    fn the_bounds_hold_the_object_at_every_instant() {
        let m = Motion::new(vec![
            Keyframe::from_srt(0.0, Vec3::ONE, Vec3::ZERO, Vec3::ZERO),
            Keyframe::from_srt(1.0, Vec3::splat(2.0), Vec3::new(30.0, 60.0, 90.0), Vec3::new(3.0, -1.0, 0.5)),
            Keyframe::from_srt(2.0, Vec3::ONE, Vec3::new(0.0, 180.0, 0.0), Vec3::new(-2.0, 0.0, 0.0)),
        ])
        .unwrap();
        let object = Aabb::from_points(&[Vec3::new(-0.5, 0.0, -0.2), Vec3::new(1.0, 0.3, 0.2)]);
        let b = m.bounds(&object);
        for i in 0..=200 {
            let at = m.at(f64::from(i) / 100.0);
            for c in 0..8 {
                let p = Vec3::new(if c & 1 == 0 { -0.5 } else { 1.0 }, if c & 2 == 0 { 0.0 } else { 0.3 }, if c & 4 == 0 { -0.2 } else { 0.2 });
                let w = at.matrix().transform_point3(p);
                for k in 0..3 {
                    assert!(w[k] >= f64::from(b.min[k]) && w[k] <= f64::from(b.max[k]), "t {i}: {w} outside {b:?}");
                }
            }
        }
    }
}
