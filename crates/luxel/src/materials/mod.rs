//! Materials: how a surface reflects light.
//!
//! A [`Material`] carries the lecture's Phong coefficients. The `phong`
//! integrator evaluates them with the classic local model
//! ([`phong`], [`blinn_phong`]).
//!
//! | key              | type                       | unit       | default            |
//! |------------------|----------------------------|------------|--------------------|
//! | `ambient`        | `[r, g, b]`, `"#rrggbb"` or a grey number | linear reflectance `ka` | `0.2` |
//! | `diffuse`        | as `ambient`               | `kd`       | `0.8`              |
//! | `specular`       | as `ambient`               | `ks`       | `0`                |
//! | `shininess`      | number ≥ 0                 | α (exponent) | `32`             |
//! | `specular_model` | `"phong"` or `"blinn-phong"` | —        | `"phong"`          |
//! | `two_sided`      | bool                       | —          | `true`             |
//! | `emission`       | as `ambient`               | radiance added as is (`Ke`) | `0` |
//! | `reflectivity`   | as `ambient`               | mirror-reflection weight (`whitted`) | `0` |
//! | `transmission`   | as `ambient`               | refraction weight, or with `fresnel` its tint | `0` |
//! | `ior`            | number > 0, a glass's name (`"BK7"`, `"fused-silica"`), `{ cauchy = [A, B] }` or `{ sellmeier = [B₁, B₂, B₃, C₁, C₂, C₃] }` | index of refraction; the last three vary with λ in spectral renders ([`crate::spectrum::dispersion`]) | `1.5` |
//! | `fresnel`        | bool                       | the dielectric Fresnel equations split reflection and refraction | `false` |
//! | `absorption`     | as `ambient`, ≥ 0          | Beer–Lambert coefficient inside, per metre | `0` |
//! | `two_sided_emission` | bool                   | `path`: emission leaves both sides (else the normal's side) | `false` |
//! | `model`          | `"classic"`, `"ggx"`, `"gltf"` | `path`: the BRDF ([`Model`]) | `"classic"` |
//! | `roughness`      | number in [0, 1]           | `ggx`, `gltf`: perceptual roughness (α = r²) | `0.5` |
//! | `metallic`       | number in [0, 1]           | `gltf`: metalness | `0` |
//! | `ambient_texture`, `diffuse_texture`, `specular_texture` | see [`crate::textures`] | multiplies the colour | none |
//!
//! The colour defaults are OpenGL 1.x's `glMaterial` defaults. With
//! `two_sided = true` the normal is turned toward the viewer before
//! shading, so both sides of a surface are lit alike; with `false` the back
//! side of a surface is lit only by the ambient term.
//!
//! ```toml
//! [materials.teal]
//! ambient = 0.2
//! diffuse = [0, 1, 1]
//! specular = 0.7
//! shininess = 64
//! specular_model = "phong"
//! ```

pub mod blinn_phong;
pub mod bsdf;
pub mod dielectric;
pub mod fresnel;
pub mod ggx;
pub mod gltf_pbr;
pub mod lambert;
pub mod mirror;
pub mod normalized_blinn_phong;
pub mod normalized_phong;
pub mod phong;

use crate::color::Color;
use crate::math::Vec3;

/// Which reflection model the `path` integrator gives a material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Model {
    /// The lecture's coefficients: Lambert `kd` plus the normalised Phong or
    /// Blinn-Phong lobe `ks`, `shininess`, `specular_model`.
    Classic,
    /// A GGX microfacet conductor: `specular` is F0, `roughness` r (α = r²).
    Ggx {
        /// Perceptual roughness in [0, 1].
        roughness: f64,
    },
    /// glTF 2.0 metallic-roughness: `diffuse` is the base colour.
    Gltf {
        /// Metalness in [0, 1].
        metallic: f64,
        /// Perceptual roughness in [0, 1].
        roughness: f64,
    },
}

impl Model {
    /// The scene-file spelling.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Model::Classic => "classic",
            Model::Ggx { .. } => "ggx",
            Model::Gltf { .. } => "gltf",
        }
    }
}

/// Which specular lobe a material uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpecularModel {
    /// `max(0, v·r)^α` with `r = reflect(−l, n)`.
    Phong,
    /// `max(0, n·h)^α` with `h = normalize(l + v)`.
    BlinnPhong,
}

impl SpecularModel {
    /// The scene-file spelling.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            SpecularModel::Phong => "phong",
            SpecularModel::BlinnPhong => "blinn-phong",
        }
    }
}

/// A `[materials.NAME]` entry.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// The name objects refer to it by.
    pub name: String,
    /// `ka`, the ambient reflectance.
    pub ambient: Color,
    /// `kd`, the diffuse reflectance.
    pub diffuse: Color,
    /// `ks`, the specular reflectance.
    pub specular: Color,
    /// `α`, the shininess exponent (≥ 0).
    pub shininess: f64,
    /// Phong or Blinn-Phong highlight.
    pub specular_model: SpecularModel,
    /// Whether the back side is shaded like the front.
    pub two_sided: bool,
    /// Light the surface gives off itself, added to the local model
    /// (MTL `Ke`; MTL `illum 0`'s constant colour).
    pub emission: Color,
    /// Mirror-reflection weight (used when `fresnel` is false).
    pub reflectivity: Color,
    /// Refraction weight; with `fresnel`, the tint of transmitted light.
    pub transmission: Color,
    /// Index of refraction of the inside (at the d line, 587.56 nm, where
    /// it varies with the wavelength).
    pub ior: f64,
    /// How the index varies with the wavelength (`ior = "BK7"`, Cauchy,
    /// Sellmeier); `None` for a constant index. Spectral renders only.
    pub dispersion: Option<crate::spectrum::Dispersion>,
    /// Whether the Fresnel equations decide reflection against refraction.
    pub fresnel: bool,
    /// Beer–Lambert absorption coefficient inside, per metre.
    pub absorption: Color,
    /// The reflection model of the `path` integrator.
    pub model: Model,
    /// Whether `emission` leaves both sides of the surface (else only the
    /// side the normal faces).
    pub two_sided_emission: bool,
    /// Index into `Scene::textures` multiplying `ambient`.
    pub ambient_texture: Option<u32>,
    /// Index into `Scene::textures` multiplying `diffuse`.
    pub diffuse_texture: Option<u32>,
    /// Index into `Scene::textures` multiplying `specular`.
    pub specular_texture: Option<u32>,
}

/// A material's colours at one surface point, textures applied.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceColors {
    /// `ka` here.
    pub ka: Color,
    /// `kd` here.
    pub kd: Color,
    /// `ks` here.
    pub ks: Color,
}

impl Default for Material {
    /// OpenGL 1.x's default material, with shininess 32.
    fn default() -> Self {
        Self {
            name: "default".into(),
            ambient: Color::splat(0.2),
            diffuse: Color::splat(0.8),
            specular: Color::ZERO,
            shininess: 32.0,
            specular_model: SpecularModel::Phong,
            two_sided: true,
            emission: Color::ZERO,
            reflectivity: Color::ZERO,
            transmission: Color::ZERO,
            ior: 1.5,
            dispersion: None,
            fresnel: false,
            absorption: Color::ZERO,
            two_sided_emission: false,
            model: Model::Classic,
            ambient_texture: None,
            diffuse_texture: None,
            specular_texture: None,
        }
    }
}

/// The two geometric factors of the local model for one light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reflection {
    /// `n·l` (unclamped; the light contributes only where it is > 0).
    pub n_dot_l: f64,
    /// `r` for Phong, `h` for Blinn-Phong.
    pub lobe_axis: Vec3,
    /// `v·r` for Phong, `n·h` for Blinn-Phong (unclamped).
    pub lobe_cos: f64,
    /// `max(0, lobe_cos)^α`.
    pub specular_factor: f64,
}

impl Material {
    /// `ka`, `kd` and `ks` at texture coordinates `uv` and world point `p`.
    #[inline]
    #[must_use]
    pub fn colors_at(&self, textures: &[crate::textures::Texture], uv: [f64; 2], p: Vec3) -> SurfaceColors {
        let apply = |c: Color, t: Option<u32>| match t.and_then(|i| textures.get(i as usize)) {
            Some(tex) => c * tex.eval(uv, p),
            None => c,
        };
        SurfaceColors {
            ka: apply(self.ambient, self.ambient_texture),
            kd: apply(self.diffuse, self.diffuse_texture),
            ks: apply(self.specular, self.specular_texture),
        }
    }

    /// The colours the local (phong, whitted) model uses: [`Material::colors_at`],
    /// with a glTF material's base colour split into its dielectric part.
    #[inline]
    #[must_use]
    pub fn local_colors_at(&self, textures: &[crate::textures::Texture], uv: [f64; 2], p: Vec3) -> SurfaceColors {
        let mut c = self.colors_at(textures, uv, p);
        if let Model::Gltf { metallic, .. } = self.model {
            c.kd *= 1.0 - metallic;
        }
        c
    }

    /// Whether the whitted integrator traces a reflected or refracted ray here.
    #[must_use]
    pub fn is_specular(&self) -> bool {
        self.fresnel || self.reflectivity != Color::ZERO || self.transmission != Color::ZERO
    }

    /// The geometric factors for unit vectors `n` (normal), `l` (toward the
    /// light) and `v` (toward the viewer).
    #[inline]
    #[must_use]
    pub fn reflection(&self, n: Vec3, l: Vec3, v: Vec3) -> Reflection {
        let (lobe_axis, lobe_cos) = match self.specular_model {
            SpecularModel::Phong => phong::lobe(n, l, v),
            SpecularModel::BlinnPhong => blinn_phong::lobe(n, l, v),
        };
        Reflection {
            n_dot_l: n.dot(l),
            lobe_axis,
            lobe_cos,
            specular_factor: phong::specular_power(lobe_cos, self.shininess),
        }
    }
}
