//! A Luxel material as a physically based BSDF, for the `path` integrator:
//! a mixture of lobes, each sampled in proportion to its weight.
//!
//! | lobe | from | BSDF |
//! |---|---|---|
//! | Lambert | `diffuse` (kd) | `kd/π` |
//! | normalised Phong | `specular` (ks), `shininess` (α), `specular_model = "phong"` | `ks (α+2)/(2π) cos^α ψ` |
//! | normalised Blinn-Phong | the same with `specular_model = "blinn-phong"` | `ks N(α) (n·h)^α` (Giesen's exact N) |
//! | GGX conductor | `model = "ggx"`: F0 = `specular`, `roughness` | `D G F / (4 cos cos)` (replaces the Phong lobe) |
//! | glTF metallic-roughness | `model = "gltf"`: base = `diffuse`, `metallic`, `roughness` | glTF 2.0 Appendix B (replaces both Lambert and Phong) |
//! | perfect mirror | `reflectivity` (when `fresnel` is false) | δ(reflect), weight `reflectivity` |
//! | smooth dielectric | `transmission` with `fresnel = true` (`ior`) | δ: reflect with probability F, refract with 1 − F, tinted |
//! | Fresnel mirror | `fresnel = true`, `transmission = 0` | δ(reflect), weight F |
//!
//! | straight refraction | `transmission` with `fresnel = false` (`ior`) | δ(refract) by Snell, weight `transmission` (total internal reflection: δ(reflect)) |
//!
//! `ambient` is not used (the ambient light is an environment here).
//!
//! **Energy.** Whatever keys a material combines, it reflects plus
//! transmits at most what it receives: each lobe has a bound on what it
//! can return at any angle ([`Energy`]: kd, ks, `reflectivity`, the
//! straight `transmission`; 1 for a Fresnel surface and for the GGX and
//! glTF lobes, whose reflection reaches 1 at grazing angles), and where the bounds
//! add up to more than 1 in a channel, every lobe is scaled down by the
//! same factor. So glass with a Phong `specular` on top is dimmed, never
//! brightened.

use super::{dielectric, ggx, gltf_pbr, lambert, mirror, normalized_blinn_phong, normalized_phong, Material, Model, SpecularModel};
use crate::color::Color;
use crate::math::{reflect, Vec3};
use crate::sampling::{cosine_hemisphere, Frame};
use crate::spectrum::Channels;

/// A sampled direction and what it carries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample<C = Color> {
    /// The new direction (unit).
    pub wi: Vec3,
    /// `f · |cos θi| / pdf`: what the path's throughput is multiplied by.
    pub weight: C,
    /// The density (for a delta lobe, the lobe's selection probability).
    pub pdf: f64,
    /// Whether the direction came from a delta (mirror or glass) lobe.
    pub delta: bool,
    /// Whether the direction depends on the wavelength (a dispersive
    /// dielectric's), so only the hero wavelength can follow it.
    pub dispersed: bool,
}

/// The glossy (non-delta, non-Lambert) part of a BSDF.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Glossy<C> {
    Phong { ks: C, alpha: f64 },
    Blinn { ks: C, alpha: f64 },
    Ggx { f0: C, alpha: f64 },
    Gltf { base: C, metallic: f64, alpha: f64 },
}

impl<C: Channels> Glossy<C> {
    fn eval(&self, n: Vec3, wo: Vec3, wi: Vec3) -> C {
        match *self {
            Glossy::Phong { ks, alpha } => normalized_phong::eval(ks, alpha, reflect(-wo, n), wi),
            Glossy::Blinn { ks, alpha } => normalized_blinn_phong::eval(ks, alpha, n, wo, wi),
            Glossy::Ggx { f0, alpha } => ggx::eval(f0, alpha, n, wo, wi),
            Glossy::Gltf { base, metallic, alpha } => gltf_pbr::eval(base, metallic, alpha, n, wo, wi),
        }
    }

    fn pdf(&self, n: Vec3, wo: Vec3, wi: Vec3) -> f64 {
        match *self {
            Glossy::Phong { alpha, .. } => normalized_phong::pdf(alpha, reflect(-wo, n), wi),
            Glossy::Blinn { alpha, .. } => normalized_blinn_phong::pdf(alpha, n, wo, wi),
            Glossy::Ggx { alpha, .. } | Glossy::Gltf { alpha, .. } => ggx::pdf(alpha, n, wo, wi),
        }
    }

    fn sample(&self, frame: &Frame, wo: Vec3, u1: f64, u2: f64) -> Vec3 {
        let n = frame.n;
        match *self {
            Glossy::Phong { alpha, .. } => Frame::new(reflect(-wo, n)).to_world(normalized_phong::sample(alpha, u1, u2)),
            Glossy::Blinn { alpha, .. } => reflect(-wo, frame.to_world(normalized_blinn_phong::sample_h(alpha, u1, u2))),
            Glossy::Ggx { alpha, .. } | Glossy::Gltf { alpha, .. } => reflect(-wo, frame.to_world(ggx::sample_h(alpha, u1, u2))),
        }
    }
}

/// The colours of a material's lobes at one point, in the path's channels
/// (RGB, or a spectrum at the path's wavelengths).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LobeColors<C> {
    /// `kd`, textures applied.
    pub kd: C,
    /// `ks`, textures applied.
    pub ks: C,
    /// `reflectivity`.
    pub reflectivity: C,
    /// `transmission`.
    pub transmission: C,
}

impl LobeColors<Color> {
    /// The RGB colours of `m` with `kd`, `ks` (textures applied).
    #[must_use]
    pub fn rgb(m: &Material, kd: Color, ks: Color) -> Self {
        Self { kd, ks, reflectivity: m.reflectivity, transmission: m.transmission }
    }
}

/// The BSDF at one surface point, in channels `C`.
#[derive(Clone, Copy, Debug)]
pub struct Bsdf<C = Color> {
    frame: Frame,
    kd: C,
    glossy: Glossy<C>,
    mirror: C,
    /// Whether the fourth lobe is a Fresnel surface (else straight refraction).
    fresnel: bool,
    fresnel_mirror: bool,
    /// Whether the fourth lobe's index of refraction varies with λ.
    dispersive: bool,
    /// The refraction tint (scaled by `scale`).
    transmission: C,
    /// The factor [`Energy`] scales every lobe by (1 when the bounds fit);
    /// `kd`, `mirror` and `transmission` are stored scaled, the glossy
    /// lobe and the Fresnel reflection are scaled when evaluated.
    scale: f64,
    /// η of the far side over η of the near side (for refraction).
    eta: f64,
    /// Selection probabilities: diffuse, phong, mirror, dielectric.
    p: [f64; 4],
}

impl Bsdf<Color> {
    /// The RGB BSDF of `m` with colours `kd`, `ks` at a point with unit
    /// shading normal `n` (turned toward the incoming direction's side),
    /// where the path arrives from the outside when `entering`.
    #[must_use]
    pub fn new(m: &Material, kd: Color, ks: Color, n: Vec3, entering: bool) -> Self {
        Self::from_lobes(m, LobeColors::rgb(m, kd, ks), m.ior, n, entering)
    }
}

impl<C: Channels> Bsdf<C> {
    /// The BSDF of `m` with its lobes' colours `c` and index of refraction
    /// `ior` (at the path's hero wavelength where `m` disperses), at a point
    /// with unit shading normal `n` on the incoming side, entering or not.
    #[must_use]
    pub fn from_lobes(m: &Material, c: LobeColors<C>, ior: f64, n: Vec3, entering: bool) -> Self {
        // Every lobe is built as the keys say, then scaled by `scale` as a
        // whole (a GGX lobe's Fresnel reaches 1 at grazing whatever F0 is,
        // so scaling F0 would not do). The selection weights keep their ratios.
        let energy = Energy::of_lobes(m, &c);
        let scale = energy.scale();
        let LobeColors { mut kd, ks, .. } = c;
        let mirror = energy.mirror;
        let (glossy, w_diffuse, w_glossy) = match m.model {
            Model::Classic => {
                let g = match m.specular_model {
                    SpecularModel::Phong => Glossy::Phong { ks, alpha: m.shininess },
                    SpecularModel::BlinnPhong => Glossy::Blinn { ks, alpha: m.shininess },
                };
                (g, kd.weight(), ks.weight())
            }
            Model::Ggx { roughness } => (Glossy::Ggx { f0: ks, alpha: (roughness * roughness).max(1e-4) }, kd.weight(), ks.weight().max(1e-3)),
            Model::Gltf { metallic, roughness } => {
                let base = kd;
                kd = C::ZERO;
                let f0 = gltf_pbr::f0(base, metallic);
                (Glossy::Gltf { base, metallic, alpha: (roughness * roughness).max(1e-4) }, base.weight() * (1.0 - metallic), f0.weight().max(0.04))
            }
        };
        // A Fresnel surface's reflection and refraction, or the straight refraction.
        let transmission = c.transmission.clamp01();
        let fresnel_mirror = m.fresnel && c.transmission == C::ZERO;
        let w_last = if m.fresnel { 1.0 } else { transmission.weight() };
        let w = [w_diffuse, w_glossy, mirror.weight(), w_last];
        let sum: f64 = w.iter().sum();
        let p = if sum > 0.0 { w.map(|x| x / sum) } else { [0.0; 4] };
        let eta = if entering { ior } else { 1.0 / ior };
        let dispersive = m.dispersion.is_some();
        Self { frame: Frame::new(n), kd: kd * scale, glossy, mirror: mirror * scale, fresnel: m.fresnel, fresnel_mirror, dispersive, transmission: transmission * scale, scale, eta, p }
    }

    /// Whether any lobe is smooth (so light sampling can help).
    #[must_use]
    pub fn has_smooth(&self) -> bool {
        self.p[0] + self.p[1] > 0.0
    }

    /// Whether the surface scatters at all.
    #[must_use]
    pub fn is_black(&self) -> bool {
        self.p.iter().all(|&x| x == 0.0)
    }

    /// The smooth lobes' value `f(wo, wi)` (delta lobes give 0).
    #[inline]
    #[must_use]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> C {
        let (diffuse, glossy) = self.eval_parts(wo, wi);
        diffuse + glossy
    }

    /// [`Bsdf::eval`] as its Lambert and glossy parts.
    #[inline]
    #[must_use]
    pub fn eval_parts(&self, wo: Vec3, wi: Vec3) -> (C, C) {
        let n = self.frame.n;
        let (co, ci) = (n.dot(wo), n.dot(wi));
        if co <= 0.0 || ci <= 0.0 {
            return (C::ZERO, C::ZERO);
        }
        let glossy = if self.p[1] > 0.0 { self.glossy.eval(n, wo, wi) * self.scale } else { C::ZERO };
        (lambert::eval(self.kd, co, ci), glossy)
    }

    /// The Lambert lobe's share of `f(wo, wi)`, per channel (0 where `f` is 0).
    #[inline]
    #[must_use]
    pub fn diffuse_share(&self, wo: Vec3, wi: Vec3) -> C {
        let (d, g) = self.eval_parts(wo, wi);
        d.zip(d + g, share)
    }

    /// The density with which [`Bsdf::sample`] picks `wi` by a smooth lobe.
    #[must_use]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f64 {
        let n = self.frame.n;
        if n.dot(wo) <= 0.0 || n.dot(wi) <= 0.0 {
            return 0.0;
        }
        let glossy = if self.p[1] > 0.0 { self.p[1] * self.glossy.pdf(n, wo, wi) } else { 0.0 };
        self.p[0] * lambert::pdf(n.dot(wi)) + glossy
    }

    /// Samples a direction for the unit `wo` (toward where the path came from).
    #[must_use]
    pub fn sample(&self, wo: Vec3, u_lobe: f64, u1: f64, u2: f64) -> Option<BsdfSample<C>> {
        let n = self.frame.n;
        let [pd, ps, pm, _] = self.p;
        let smooth = |wi: Vec3| {
            let pdf = self.pdf(wo, wi);
            (pdf > 0.0).then(|| BsdfSample { wi, weight: self.eval(wo, wi) * n.dot(wi) / pdf, pdf, delta: false, dispersed: false })
        };
        let delta = |wi: Vec3, weight: C, pdf: f64, dispersed: bool| Some(BsdfSample { wi, weight, pdf, delta: true, dispersed });
        if u_lobe < pd {
            smooth(self.frame.to_world(cosine_hemisphere(u1, u2)))
        } else if u_lobe < pd + ps {
            smooth(self.glossy.sample(&self.frame, wo, u1, u2))
        } else if u_lobe < pd + ps + pm {
            let (wi, w) = mirror::sample(self.mirror, n, wo);
            delta(wi, w / pm, pm, false)
        } else if self.p[3] > 0.0 {
            let p = self.p[3];
            if !self.fresnel {
                let (wi, w) = dielectric::straight(self.transmission, self.eta, n, wo);
                return delta(wi, w / p, p, self.dispersive);
            }
            if self.fresnel_mirror {
                let (wi, f) = dielectric::coat(self.eta, n, wo);
                return delta(wi, C::splat(f * self.scale) / p, p, self.dispersive);
            }
            // Choose reflection with probability F (the u1 dimension), else refraction.
            let (wi, w, branch) = dielectric::sample(self.transmission, self.eta, n, wo, u1);
            let w = if branch_reflects(wi, n) { w * self.scale } else { w };
            delta(wi, w / p, p * branch, self.dispersive)
        } else {
            None
        }
    }
}

#[inline]
fn share(part: f64, whole: f64) -> f64 {
    if whole > 0.0 { part / whole } else { 0.0 }
}

/// Whether a sampled direction left on the normal's side (a reflection).
#[inline]
fn branch_reflects(wi: Vec3, n: Vec3) -> bool {
    wi.dot(n) > 0.0
}

/// The most each of a material's lobes can return, per channel, at any
/// angle: the bounds whose sum [`Bsdf::new`] keeps at or below 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Energy<C = Color> {
    /// Lambert's `kd` (0 for glTF, whose lobes are in `glossy`).
    pub diffuse: C,
    /// The glossy lobe: `ks` (classic); 1 for GGX and glTF, whose Fresnel
    /// term reaches 1 at grazing angles.
    pub glossy: C,
    /// The mirror's `reflectivity` (without `fresnel`).
    pub mirror: C,
    /// The refraction or Fresnel surface: `transmission` (without
    /// `fresnel`); 1 with `fresnel`.
    pub transmission: C,
}

impl Energy<Color> {
    /// The bounds of `m` with RGB colours `kd`, `ks` (textures applied).
    #[must_use]
    pub fn of(m: &Material, kd: Color, ks: Color) -> Self {
        Self::of_lobes(m, &LobeColors::rgb(m, kd, ks))
    }
}

impl<C: Channels> Energy<C> {
    /// The bounds of `m` with its lobes' colours `c`.
    #[must_use]
    pub fn of_lobes(m: &Material, c: &LobeColors<C>) -> Self {
        let (diffuse, glossy) = match m.model {
            Model::Classic => (c.kd, c.ks),
            // Schlick's Fresnel reaches 1 at grazing angles whatever F0 is.
            Model::Ggx { .. } => (c.kd, C::ONE),
            Model::Gltf { .. } => (C::ZERO, C::ONE),
        };
        let mirror = if m.fresnel { C::ZERO } else { c.reflectivity };
        let transmission = if m.fresnel { C::ONE } else { c.transmission.clamp01() };
        Self { diffuse, glossy, mirror, transmission }
    }

    /// The largest channel of the bounds' sum.
    #[must_use]
    pub fn total(&self) -> f64 {
        (self.diffuse + self.glossy + self.mirror + self.transmission).max_element()
    }

    /// The factor every lobe is scaled by: `1 / total` where the total exceeds 1.
    #[must_use]
    pub fn scale(&self) -> f64 {
        let t = self.total();
        if t > 1.0 { 1.0 / t } else { 1.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    /// Every BSDF kind the tests sweep.
    fn all_kinds() -> Vec<(&'static str, Material)> {
        let m = |kd: f64, ks: f64, alpha: f64, model: Model, sm: SpecularModel| Material {
            diffuse: Color::splat(kd),
            specular: Color::splat(ks),
            shininess: alpha,
            model,
            specular_model: sm,
            ..Material::default()
        };
        vec![
            ("lambert", m(0.9, 0.0, 1.0, Model::Classic, SpecularModel::Phong)),
            ("phong", m(0.3, 0.6, 25.0, Model::Classic, SpecularModel::Phong)),
            ("blinn-phong", m(0.2, 0.7, 60.0, Model::Classic, SpecularModel::BlinnPhong)),
            ("ggx rough", m(0.0, 0.9, 1.0, Model::Ggx { roughness: 0.6 }, SpecularModel::Phong)),
            ("ggx smooth", m(0.0, 0.9, 1.0, Model::Ggx { roughness: 0.2 }, SpecularModel::Phong)),
            ("gltf dielectric", m(0.8, 0.0, 1.0, Model::Gltf { metallic: 0.0, roughness: 0.5 }, SpecularModel::Phong)),
            ("gltf metal", m(0.9, 0.0, 1.0, Model::Gltf { metallic: 1.0, roughness: 0.35 }, SpecularModel::Phong)),
        ]
    }

    #[test]
    fn every_model_conserves_energy_and_is_reciprocal() {
        for (name, m) in all_kinds() {
            let b = Bsdf::new(&m, m.diffuse, m.specular, Vec3::Z, true);
            for k in 0..6 {
                let theta = f64::from(k) / 6.0 * 1.45;
                let wo = Vec3::new(theta.sin(), 0.0, theta.cos());
                let a = albedo(&b, wo, 60_000);
                assert!(a <= 1.0 + 0.015, "{name} at θ {theta}: albedo {a}");
            }
            let mut rng = Rng::for_sample(5, 6, 7, 8);
            for _ in 0..500 {
                let a = cosine_hemisphere(rng.next_f64(), rng.next_f64());
                let c = cosine_hemisphere(rng.next_f64(), rng.next_f64());
                let (x, y) = (b.eval(a, c), b.eval(c, a));
                assert!((x - y).abs().max_element() <= 1e-9 * (1.0 + x.max_element()), "{name}: f(a, c) = {x}, f(c, a) = {y}");
            }
        }
    }

    /// Pearson's χ² of sampled directions against the reported pdf over a
    /// θ × φ grid (cells with too few expected samples pooled), compared
    /// with the χ² quantile at p = 0.001 (Wilson–Hilferty).
    #[test]
    fn sampling_passes_a_chi_square_test_against_its_pdf() {
        let (nt, np, n) = (16usize, 32usize, 400_000usize);
        for (name, m) in all_kinds() {
            let b = Bsdf::new(&m, m.diffuse, m.specular, Vec3::Z, true);
            for theta_o in [0.3f64, 1.0] {
                let wo = Vec3::new(theta_o.sin(), 0.0, theta_o.cos());
                let cell = |wi: Vec3| {
                    let t = (wi.z.clamp(-1.0, 1.0).acos() / std::f64::consts::FRAC_PI_2 * nt as f64) as usize;
                    let p = ((wi.y.atan2(wi.x) + std::f64::consts::PI) / (2.0 * std::f64::consts::PI) * np as f64) as usize;
                    t.min(nt - 1) * np + p.min(np - 1)
                };
                let mut observed = vec![0f64; nt * np];
                let mut rng = Rng::for_sample(11, 12, 13, 14);
                let mut taken = 0usize;
                for _ in 0..n {
                    if let Some(s) = b.sample(wo, rng.next_f64(), rng.next_f64(), rng.next_f64()) {
                        if !s.delta && s.wi.z > 0.0 {
                            observed[cell(s.wi)] += 1.0;
                            taken += 1;
                        }
                    }
                }
                // Expected counts: the pdf integrated over each cell (8 × 8 sub-samples).
                let mut expected = vec![0f64; nt * np];
                for (c, e) in expected.iter_mut().enumerate() {
                    let (ti, pi) = (c / np, c % np);
                    let sub = 8;
                    for a in 0..sub {
                        for bb in 0..sub {
                            let th = (ti as f64 + (a as f64 + 0.5) / sub as f64) / nt as f64 * std::f64::consts::FRAC_PI_2;
                            let ph = (pi as f64 + (bb as f64 + 0.5) / sub as f64) / np as f64 * 2.0 * std::f64::consts::PI - std::f64::consts::PI;
                            let wi = Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
                            let dw = th.sin() * (std::f64::consts::FRAC_PI_2 / (nt * sub) as f64) * (2.0 * std::f64::consts::PI / (np * sub) as f64);
                            *e += b.pdf(wo, wi) * dw;
                        }
                    }
                    *e *= n as f64;
                }
                let total_expected: f64 = expected.iter().sum();
                assert!((total_expected - taken as f64).abs() / (taken as f64) < 0.02, "{name}: pdf mass {total_expected} vs {taken} samples");
                // Pool small cells.
                let (mut chi2, mut dof, mut pool_o, mut pool_e) = (0.0, 0usize, 0.0, 0.0);
                let mut order: Vec<usize> = (0..nt * np).collect();
                order.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
                for c in order {
                    if expected[c] < 5.0 {
                        pool_o += observed[c];
                        pool_e += expected[c];
                        if pool_e >= 5.0 {
                            chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
                            dof += 1;
                            pool_o = 0.0;
                            pool_e = 0.0;
                        }
                    } else {
                        chi2 += (observed[c] - expected[c]) * (observed[c] - expected[c]) / expected[c];
                        dof += 1;
                    }
                }
                let k = (dof.max(2) - 1) as f64;
                let z = 3.09;
                let threshold = k * (1.0 - 2.0 / (9.0 * k) + z * (2.0 / (9.0 * k)).sqrt()).powi(3);
                assert!(chi2 < threshold, "{name} at θo {theta_o}: χ² = {chi2:.1} > {threshold:.1} ({dof} cells)");
            }
        }
    }

    fn material(kd: f64, ks: f64, alpha: f64) -> Material {
        Material { diffuse: Color::splat(kd), specular: Color::splat(ks), shininess: alpha, ..Material::default() }
    }

    /// ∫ f cos dω by importance sampling: the albedo for light from `wo`.
    fn albedo(b: &Bsdf, wo: Vec3, n: usize) -> f64 {
        let mut rng = Rng::for_sample(3, 1, 4, 1);
        (0..n).filter_map(|_| b.sample(wo, rng.next_f64(), rng.next_f64(), rng.next_f64())).map(|s| s.weight.x).sum::<f64>() / n as f64
    }

    #[test]
    fn reflects_at_most_what_it_receives_at_every_angle() {
        for (kd, ks, alpha) in [(1.0, 0.0, 1.0), (0.0, 1.0, 1.0), (0.0, 1.0, 10.0), (0.0, 1.0, 100.0), (0.5, 0.5, 30.0), (0.8, 0.7, 16.0)] {
            let m = material(kd, ks, alpha);
            let b = Bsdf::new(&m, m.diffuse, m.specular, Vec3::Z, true);
            for k in 0..8 {
                let theta = f64::from(k) / 8.0 * 1.5;
                let wo = Vec3::new(theta.sin(), 0.0, theta.cos());
                let a = albedo(&b, wo, 100_000);
                assert!(a <= 1.0 + 0.01, "kd {kd} ks {ks} α {alpha} at θ {theta}: albedo {a}");
                if k == 0 && kd + ks <= 1.0 {
                    // At normal incidence the normalised lobes reflect exactly kd + ks.
                    assert!((a - (kd + ks)).abs() < 0.02, "kd {kd} ks {ks} α {alpha}: {a}");
                }
            }
        }
    }

    #[test]
    fn smooth_lobes_are_reciprocal() {
        let m = material(0.4, 0.5, 20.0);
        let b = Bsdf::new(&m, m.diffuse, m.specular, Vec3::Z, true);
        let mut rng = Rng::for_sample(9, 9, 9, 9);
        for _ in 0..1000 {
            let a = cosine_hemisphere(rng.next_f64(), rng.next_f64());
            let c = cosine_hemisphere(rng.next_f64(), rng.next_f64());
            assert!((b.eval(a, c) - b.eval(c, a)).abs().max_element() < 1e-12);
        }
    }

    #[test]
    fn sampling_matches_its_pdf() {
        // The weights' mean equals ∫ f cos, computed independently by a fine
        // quadrature over the hemisphere: the sampler draws from the pdf it reports.
        let m = material(0.3, 0.6, 12.0);
        let b = Bsdf::new(&m, m.diffuse, m.specular, Vec3::Z, true);
        let wo = Vec3::new(0.5f64.sin(), 0.0, 0.5f64.cos());
        let (nt, np) = (400, 800);
        let mut quad = 0.0;
        for i in 0..nt {
            let th = (f64::from(i) + 0.5) / f64::from(nt) * std::f64::consts::FRAC_PI_2;
            for j in 0..np {
                let ph = (f64::from(j) + 0.5) / f64::from(np) * 2.0 * std::f64::consts::PI;
                let wi = Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
                let dw = th.sin() * (std::f64::consts::FRAC_PI_2 / f64::from(nt)) * (2.0 * std::f64::consts::PI / f64::from(np));
                quad += b.eval(wo, wi).x * wi.z * dw;
            }
        }
        let mc = albedo(&b, wo, 400_000);
        assert!((mc - quad).abs() < 0.01, "sampled {mc} vs quadrature {quad}");
        // And the pdf integrates to 1 (up to what falls below the surface).
        let mut total = 0.0;
        for i in 0..nt {
            let th = (f64::from(i) + 0.5) / f64::from(nt) * std::f64::consts::FRAC_PI_2;
            for j in 0..np {
                let ph = (f64::from(j) + 0.5) / f64::from(np) * 2.0 * std::f64::consts::PI;
                let wi = Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
                total += b.pdf(wo, wi) * th.sin() * (std::f64::consts::FRAC_PI_2 / f64::from(nt)) * (2.0 * std::f64::consts::PI / f64::from(np));
            }
        }
        assert!(total <= 1.0 + 1e-3 && total > 0.9, "{total}");
    }
}
