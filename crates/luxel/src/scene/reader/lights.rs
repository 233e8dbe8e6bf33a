//! `[[lights]]`: every light kind, its falloff and its cone.

use super::*;
use crate::lights::LightMoves;
use crate::spectrum::Spectrum;

impl Reader<'_> {
    pub(super) fn light(&mut self, node: &Node, index: usize, base: &Path) -> Option<Light> {
        let kind = self.kind(node, &format!("lights[{index}]"), LIGHT_TYPES)?;
        let mut allowed = LIGHT_KEYS.to_vec();
        allowed.extend_from_slice(light_keys(kind));
        let elsewhere: Vec<(&str, &str)> = SPOT_KEYS
            .iter()
            .chain(["direction"].iter())
            .filter(|k| !allowed.contains(k))
            .map(|k| (*k, if POINT_KEYS.contains(k) { "point and spot lights" } else if *k == "direction" { "directional and spot lights" } else { "spot lights" }))
            .collect();
        let what = format!("lights[{index}] ({kind})");
        let f = self.table(node, &what, &allowed, &elsewhere)?;
        let spectrum = self.light_spectrum(&f, kind);
        let color = spectrum.as_ref().map_or_else(|| self.color(&f, "color").unwrap_or(Color::ONE), Spectrum::rgb);
        let intensity = self.number_where(&f, "intensity", |i| i >= 0.0, "≥ 0").unwrap_or(1.0);
        let shadows = self.boolean(&f, "shadows").unwrap_or(true);
        let name = self.string(&f, "name").map_or_else(|| format!("{kind} #{index}"), str::to_string);
        // Keyframed position and direction: the kind is built at the first key.
        let (position, position_track, position_ok) = self.vec3_or_track(&f, "position");
        let (direction, direction_track, direction_ok) = if matches!(kind, "directional" | "spot") { self.direction_or_track(&f) } else { (None, None, true) };
        if !(position_ok && direction_ok) {
            return None;
        }
        let moves = (position_track.is_some() || direction_track.is_some()).then(|| Box::new(LightMoves { position: position_track, direction: direction_track, carried: None }));
        let light_kind = match kind {
            "ambient" => Some(LightKind::Ambient(AmbientLight)),
            "directional" => direction.map(|direction| LightKind::Directional(DirectionalLight { direction })),
            "point" => {
                let position = position.unwrap_or(Vec3::ZERO);
                self.falloff(&f).map(|falloff| LightKind::Point(PointLight { position, falloff }))
            }
            "environment" => {
                let rotate = self.number(&f, "rotate").unwrap_or(0.0);
                match (f.get("file"), self.string(&f, "file")) {
                    (Some(node), Some(file)) => {
                        let path = base.join(file);
                        match self.files.read(&path).map_err(|e| format!("cannot read the image: {e}")).and_then(|bytes| crate::textures::ImageTexture::from_file(&path, &bytes, false, crate::textures::Wrap::Repeat)) {
                            Ok(img) => Some(LightKind::Environment(Box::new(crate::lights::EnvironmentMap::new(img, rotate)))),
                            Err(e) => {
                                self.err(&node.span, format!("{}: {}: {e}", f.what, path.display()), Some("an environment map is an equirectangular EXR or Radiance .hdr image, relative to the scene file".into()));
                                None
                            }
                        }
                    }
                    (None, _) => {
                        self.missing(&f, "file", "\"sky.exr\"");
                        None
                    }
                    _ => None,
                }
            }
            _ => self.spot(&f, position.unwrap_or(Vec3::ZERO), direction),
        };
        Some(Light { name, color, intensity, shadows, spectrum, moves, kind: light_kind? })
    }

    pub(super) fn falloff(&mut self, f: &Fields<'_>) -> Option<DistanceFalloff> {
        let range = match f.get("range") {
            Some(_) => Some(self.number_where(f, "range", |r| r > 0.0, "> 0 (metres)")?),
            None => None,
        };
        let curve = match f.get("falloff") {
            None => FalloffCurve::InverseSquare,
            Some(node) if matches!(node.value, Value::Array(_)) => {
                let want = "[constant, linear, quadratic]";
                let v = self.numbers(node, "falloff", f, 3, want, "[1, 0.09, 0.032]")?;
                if v.iter().any(|&c| c < 0.0) || v.iter().all(|&c| c == 0.0) {
                    self.err(&node.span, format!("`falloff` of {} must have coefficients ≥ 0, not all zero", f.what), Some("OpenGL's default is [1, 0, 0]".into()));
                    return None;
                }
                FalloffCurve::Polynomial { constant: v[0], linear: v[1], quadratic: v[2] }
            }
            Some(_) => match self.choice(f, "falloff", &["inverse-square", "none"])? {
                "none" => FalloffCurve::None,
                _ => FalloffCurve::InverseSquare,
            },
        };
        Some(DistanceFalloff { curve, range })
    }

    /// A spot light at `position` along `direction` (both the first
    /// keyframe's where it moves; `None` where the direction was wrong).
    pub(super) fn spot(&mut self, f: &Fields<'_>, position: Vec3, direction: Option<Vec3>) -> Option<LightKind> {
        let falloff = self.falloff(f);
        let cone = match f.get("cone") {
            None => Some(ConeCurve::Gltf),
            Some(node) if matches!(node.value, Value::Table(_)) => {
                let c = self.table(node, &format!("the cone of {}", f.what), &["exponent"], &[])?;
                if c.get("exponent").is_none() {
                    self.missing(&c, "exponent", "10");
                    return None;
                }
                self.number_where(&c, "exponent", |e| e >= 0.0, "≥ 0").map(ConeCurve::Exponent)
            }
            Some(_) => self.choice(f, "cone", &["gltf", "smoothstep"]).map(|s| if s == "gltf" { ConeCurve::Gltf } else { ConeCurve::Smoothstep }),
        };
        let outer = self.number_where(f, "outer_angle", |a| a > 0.0 && a <= 90.0, "in (0, 90] degrees (a half-angle)");
        let inner = self.number_where(f, "inner_angle", |a| a >= 0.0, "≥ 0 degrees");
        if f.get("outer_angle").is_some() && outer.is_none() || f.get("inner_angle").is_some() && inner.is_none() {
            return None;
        }
        let (outer, inner) = (outer.unwrap_or(45.0), inner.unwrap_or(0.0));
        if let (Some(ConeCurve::Exponent(_)), Some(node)) = (cone, f.get("inner_angle")) {
            self.err(&node.span, format!("`inner_angle` of {} has no effect with an exponent cone", f.what), Some("remove it (OpenGL's spot has only a cutoff, `outer_angle`), or use cone = \"gltf\" or \"smoothstep\"".into()));
            return None;
        }
        if !matches!(cone, Some(ConeCurve::Exponent(_))) && outer <= inner {
            let at = f.get("outer_angle").or(f.get("inner_angle")).map_or(f.span.clone(), |n| n.span.clone());
            self.err(&at, format!("`outer_angle` ({outer}°) of {} must be greater than `inner_angle` ({inner}°)", f.what), Some("the light fades from the inner to the outer half-angle".into()));
            return None;
        }
        Some(LightKind::Spot(SpotLight::new(position, direction?, inner.to_radians(), outer.to_radians(), cone?, falloff?)))
    }
}
