//! glTF 2.0 (`.gltf` with external or data-URI buffers, and `.glb`): the
//! default scene's node hierarchy with its transforms, triangle meshes,
//! materials, cameras and KHR_lights_punctual lights.
//!
//! Materials (metallic-roughness) become Phong materials:
//!
//! | glTF | Luxel |
//! |---|---|
//! | `baseColorFactor` | `diffuse` (the classic integrators use × (1 − `metallicFactor`); `ambient` is that product) |
//! | F0 = 0.04 (KHR_materials_specular: 0.04 × `specularColorFactor` × `specularFactor`) mixed toward `baseColorFactor` by `metallicFactor` | `specular` |
//! | `roughnessFactor` r | `shininess` α = 2/r⁴ − 2, clamped to [1, 10000] (the Phong lobe as wide as GGX with α = r²) |
//! | `emissiveFactor` × KHR_materials_emissive_strength | `emission` (left out, with a warning, where an `emissiveTexture` would multiply it: textures are not read for emission) |
//! | the whole model | `model = "gltf"` with `metallic`, `roughness`: the `path` integrator renders glTF's BRDF (Appendix B) |
//! | `doubleSided` | `two_sided` |
//! | `baseColorTexture` (TEXCOORD_0) | `diffuse_texture` and `ambient_texture` (sRGB; sampler wrap: clamp or repeat) |
//!
//! Lights keep their colour, `range` and cone angles (`cone = "gltf"`, the
//! spec's curve; angles in radians become degrees). Their photometric
//! intensities become Luxel's radiometric ones at 683 lm/W, the luminous
//! efficacy the glTF ecosystem assumes: point and spot candela (lm/sr) →
//! W/sr = cd / 683; directional lux (lm/m²) → W/m² = lx / 683. Lights
//! and cameras take their node's world transform (light along −Z).
//!
//! Primitive modes other than triangles (points, lines) are refused, as are
//! accessors that reach outside their buffers, non-finite positions, node
//! cycles and buffers that are missing or shorter than declared.

use super::{ImportError, Model, ModelPart};
use crate::camera::{Camera, Projection};
use crate::color::Color;
use crate::geometry::TriangleMesh;
use crate::lights::{ConeCurve, DirectionalLight, DistanceFalloff, FalloffCurve, Light, LightKind, PointLight, SpotLight};
use crate::materials::{Material, SpecularModel};
use crate::math::{Mat4, Vec3, Vec4};
use base64::Engine;
use gltf::mesh::Mode;
use gltf::Semantic;
use crate::scene::files::FileSource;
use std::path::Path;

/// Lumens per watt assumed when photometric glTF units become radiometric.
pub const LUMENS_PER_WATT: f64 = 683.0;

/// Reads glTF or GLB bytes; `path` names them in errors, and external
/// buffers and images are found beside it.
///
/// # Errors
/// [`ImportError`] naming the file and the problem.
pub fn parse(bytes: &[u8], path: &Path, files: &dyn FileSource) -> Result<Model, ImportError> {
    let fail = |m: String| ImportError::new(path, m);
    check_glb_header(bytes).map_err(&fail)?;
    // Read once, checked where the gltf crate's validation would panic, then validated.
    let invalid = |e: gltf::Error| fail(format!("not a valid glTF file: {e}"));
    let gltf::Gltf { document, blob } = gltf::Gltf::from_slice_without_validation(bytes).map_err(invalid)?;
    check_position_accessors(document.as_json()).map_err(&fail)?;
    let doc = gltf::Gltf { document: gltf::Document::from_json(document.into_json()).map_err(invalid)?, blob };
    let buffers = load_buffers(&doc, path, files)?;
    let mut model = Model::default();
    for m in doc.materials() {
        let mut mat = material(&m, model.materials.len());
        if let Some(info) = m.pbr_metallic_roughness().base_color_texture() {
            match texture(&doc, &info.texture(), &buffers, path, files) {
                Ok(t) if info.tex_coord() == 0 => {
                    model.textures.push(t);
                    mat.diffuse_texture = Some(model.textures.len() as u32 - 1);
                    mat.ambient_texture = mat.diffuse_texture;
                }
                Ok(_) => model.warnings.push(format!("{}: material \"{}\": baseColorTexture uses TEXCOORD_{}; only TEXCOORD_0 is read", path.display(), mat.name, info.tex_coord())),
                Err(e) => model.warnings.push(format!("{}: material \"{}\": {e}; the base colour texture is left out", path.display(), mat.name)),
            }
        }
        if m.emissive_texture().is_some() && mat.emission != Color::ZERO {
            // The texture multiplies emissiveFactor; without it the whole
            // surface would glow at the factor (often white): leave both out.
            model.warnings.push(format!(
                "{}: material \"{}\": emissiveTexture is not read, so its emission (emissiveFactor {:?} × the texture) is left out",
                path.display(),
                mat.name,
                m.emissive_factor()
            ));
            mat.emission = Color::ZERO;
        }
        model.materials.push(mat);
    }
    let scene = doc.default_scene().or_else(|| doc.scenes().next()).ok_or_else(|| fail("the file has no scene to show".into()))?;
    let mut ctx = Walk { doc: &doc, buffers: &buffers, path, model: &mut model, visited: vec![false; doc.nodes().count()] };
    for node in scene.nodes() {
        ctx.node(&node, Mat4::IDENTITY, 0)?;
    }
    if model.parts.is_empty() {
        model.warnings.push(format!("{}: the scene has no triangle meshes", path.display()));
    }
    Ok(model)
}

/// The GLB container's header, checked before the parser reads it (it
/// subtracts the header size from the declared length unchecked).
fn check_glb_header(bytes: &[u8]) -> Result<(), String> {
    if !bytes.starts_with(b"glTF") {
        return Ok(());
    }
    let word = |at: usize| bytes.get(at..at + 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
    let (Some(version), Some(length)) = (word(4), word(8)) else {
        return Err(format!("the GLB header is cut short: {} bytes, 12 needed", bytes.len()));
    };
    if version != 2 {
        return Err(format!("GLB version {version}; Luxel reads glTF 2.0 (version 2)"));
    }
    if (length as usize) < 20 || length as usize > bytes.len() {
        return Err(format!("the GLB header declares {length} bytes, but a GLB needs at least 20 and the file has {}", bytes.len()));
    }
    Ok(())
}

fn load_buffers(doc: &gltf::Gltf, path: &Path, files: &dyn FileSource) -> Result<Vec<Vec<u8>>, ImportError> {
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut out = Vec::new();
    for b in doc.buffers() {
        let data = match b.source() {
            gltf::buffer::Source::Bin => doc.blob.clone().ok_or_else(|| ImportError::new(path, format!("buffer {} refers to the GLB binary chunk, which is missing", b.index())))?,
            gltf::buffer::Source::Uri(uri) => {
                if let Some(rest) = uri.strip_prefix("data:") {
                    let (_, payload) = rest.split_once(";base64,").ok_or_else(|| ImportError::new(path, format!("buffer {}: only base64 data URIs are supported", b.index())))?;
                    base64::engine::general_purpose::STANDARD.decode(payload).map_err(|e| ImportError::new(path, format!("buffer {}: bad base64 data: {e}", b.index())))?
                } else {
                    let file = dir.join(percent_decode(uri));
                    files.read(&file).map_err(|e| ImportError::new(path, format!("buffer {}: cannot read \"{}\": {e}", b.index(), file.display())))?
                }
            }
        };
        if data.len() < b.length() {
            return Err(ImportError::new(path, format!("buffer {} declares {} bytes but holds {}", b.index(), b.length(), data.len())));
        }
        out.push(data);
    }
    Ok(out)
}

/// Refuses a mesh primitive whose POSITION accessor does not exist: the
/// `gltf` crate's own validation indexes it before checking it, and panics
/// (found by fuzzing).
fn check_position_accessors(root: &gltf::json::Root) -> Result<(), String> {
    use gltf::json::validation::Checked;
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            if let Some(a) = primitive.attributes.get(&Checked::Valid(gltf::Semantic::Positions)) {
                if a.value() >= root.accessors.len() {
                    return Err(format!("not a valid glTF file: mesh {m}, primitive {p}: its POSITION accessor {} does not exist (the file has {})", a.value(), root.accessors.len()));
                }
            }
        }
    }
    Ok(())
}

/// `%20`-style escapes in a relative URI.
fn percent_decode(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' && i + 2 < b.len() {
            if let Some(v) = std::str::from_utf8(&b[i + 1..i + 3]).ok().and_then(|h| u8::from_str_radix(h, 16).ok()) {
                out.push(v);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// A glTF texture's image (from a buffer view, a data URI or a file) as an sRGB colour map.
fn texture(doc: &gltf::Document, t: &gltf::Texture<'_>, buffers: &[Vec<u8>], path: &Path, files: &dyn FileSource) -> Result<crate::textures::Texture, String> {
    use crate::textures::{ImageTexture, Texture, Wrap};
    use gltf::texture::WrappingMode;
    let wrap = if t.sampler().wrap_s() == WrappingMode::ClampToEdge { Wrap::Clamp } else { Wrap::Repeat };
    // The gltf crate's `Image::source` unwraps what it does not check
    // (found by fuzzing): refuse those images first.
    let json = doc.as_json();
    let image = json.images.get(t.source().index()).ok_or("its image does not exist")?;
    match &image.buffer_view {
        Some(view) if view.value() >= json.buffer_views.len() => return Err(format!("its image's bufferView {} does not exist", view.value())),
        Some(_) if image.mime_type.is_none() => return Err("its image is in a bufferView but has no `mimeType`".into()),
        None if image.uri.is_none() => return Err("its image has neither a `uri` nor a `bufferView`".into()),
        _ => {}
    }
    let bytes: Vec<u8> = match t.source().source() {
        gltf::image::Source::View { view, .. } => {
            let data = buffers.get(view.buffer().index()).ok_or("its image's buffer view names a missing buffer")?;
            data.get(view.offset()..view.offset() + view.length()).ok_or("its image's buffer view reaches outside the buffer")?.to_vec()
        }
        gltf::image::Source::Uri { uri, .. } => {
            if let Some(rest) = uri.strip_prefix("data:") {
                let (_, payload) = rest.split_once(";base64,").ok_or("only base64 data URIs are supported")?;
                base64::engine::general_purpose::STANDARD.decode(payload).map_err(|e| format!("bad base64 image data: {e}"))?
            } else {
                let file = path.parent().unwrap_or(Path::new("")).join(percent_decode(uri));
                files.read(&file).map_err(|e| format!("cannot read image \"{}\": {e}", file.display()))?
            }
        }
    };
    Ok(Texture::Image(ImageTexture::decode(&bytes, true, wrap)?))
}

fn material(m: &gltf::Material<'_>, index: usize) -> Material {
    let pbr = m.pbr_metallic_roughness();
    let [r, g, b, _] = pbr.base_color_factor();
    let base = Color::new(r.into(), g.into(), b.into());
    let metallic = f64::from(pbr.metallic_factor()).clamp(0.0, 1.0);
    let rough = f64::from(pbr.roughness_factor()).clamp(0.0, 1.0);
    let dielectric_f0 = match m.specular() {
        Some(s) => {
            let [a, b, c] = s.specular_color_factor();
            (Color::new(a.into(), b.into(), c.into()) * 0.04).min(Color::ONE) * f64::from(s.specular_factor())
        }
        None => Color::splat(0.04),
    };
    let diffuse = base * (1.0 - metallic);
    let [er, eg, eb] = m.emissive_factor();
    let strength = f64::from(m.emissive_strength().unwrap_or(1.0));
    Material {
        name: m.name().map_or_else(|| format!("material #{index}"), str::to_string),
        ambient: diffuse,
        // The base colour; the classic integrators take (1 − metallic) of it
        // (`Material::local_colors_at`), `path` renders the glTF model itself.
        diffuse: base,
        specular: dielectric_f0 * (1.0 - metallic) + base * metallic,
        shininess: (2.0 / rough.max(1e-3).powi(4) - 2.0).clamp(1.0, 10_000.0),
        specular_model: SpecularModel::BlinnPhong,
        two_sided: m.double_sided(),
        emission: Color::new(er.into(), eg.into(), eb.into()) * strength,
        // The path integrator renders the authors' model itself.
        model: crate::materials::Model::Gltf { metallic, roughness: rough },
        ..Material::default()
    }
}

struct Walk<'a> {
    doc: &'a gltf::Gltf,
    buffers: &'a [Vec<u8>],
    path: &'a Path,
    model: &'a mut Model,
    visited: Vec<bool>,
}

impl Walk<'_> {
    fn fail(&self, m: String) -> ImportError {
        ImportError::new(self.path, m)
    }

    fn node(&mut self, node: &gltf::Node<'_>, parent: Mat4, depth: usize) -> Result<(), ImportError> {
        let i = node.index();
        if depth > 256 || self.visited.get(i).copied().unwrap_or(true) {
            return Err(self.fail(format!("node {i} appears twice in the hierarchy (a cycle, or a node with two parents)")));
        }
        self.visited[i] = true;
        let local = Mat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
        let world = parent * local;
        if !world.is_finite() {
            return Err(self.fail(format!("node {i} has a non-finite transform")));
        }
        if let Some(mesh) = node.mesh() {
            for (k, prim) in mesh.primitives().enumerate() {
                let name = format!("{}#{k}", mesh.name().map_or_else(|| format!("mesh {}", mesh.index()), str::to_string));
                let part = self.primitive(&prim, &name, &world)?;
                self.model.parts.push(part);
            }
        }
        if let Some(light) = node.light() {
            let l = self.light(light.index(), &world)?;
            self.model.lights.push(l);
        }
        if let (Some(cam), None) = (node.camera(), &self.model.camera) {
            self.model.camera = camera(&cam, &world);
        }
        for child in node.children() {
            self.node(&child, world, depth + 1)?;
        }
        Ok(())
    }

    fn primitive(&self, prim: &gltf::Primitive<'_>, name: &str, world: &Mat4) -> Result<ModelPart, ImportError> {
        let mode = prim.mode();
        if !matches!(mode, Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan) {
            return Err(self.fail(format!("{name}: primitive mode {mode:?} is not supported; Luxel renders triangle meshes only")));
        }
        let pos = prim.get(&Semantic::Positions).ok_or_else(|| self.fail(format!("{name}: the primitive has no POSITION attribute")))?;
        let positions: Vec<[f32; 3]> = self.floats::<3>(&pos, name, "POSITION")?;
        let normals = match prim.get(&Semantic::Normals) {
            Some(a) => self.floats::<3>(&a, name, "NORMAL")?,
            None => Vec::new(),
        };
        // glTF's texture origin is the image's top-left; Luxel's the bottom-left.
        let uvs = match prim.get(&Semantic::TexCoords(0)) {
            Some(a) => self.floats::<2>(&a, name, "TEXCOORD_0")?.into_iter().map(|[u, v]| [u, 1.0 - v]).collect(),
            None => Vec::new(),
        };
        if (!normals.is_empty() && normals.len() != positions.len()) || (!uvs.is_empty() && uvs.len() != positions.len()) {
            return Err(self.fail(format!("{name}: attribute counts differ from POSITION's {}", positions.len())));
        }
        let indices: Vec<u32> = match prim.indices() {
            Some(a) => self.indices(&a, name)?,
            None => (0..positions.len() as u32).collect(),
        };
        let triangles: Vec<[u32; 3]> = match mode {
            Mode::Triangles => indices.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
            Mode::TriangleStrip => (2..indices.len()).map(|i| if i % 2 == 0 { [indices[i - 2], indices[i - 1], indices[i]] } else { [indices[i - 1], indices[i - 2], indices[i]] }).collect(),
            _ => (2..indices.len()).map(|i| [indices[0], indices[i - 1], indices[i]]).collect(),
        };
        if let Some(bad) = indices.iter().find(|&&i| i as usize >= positions.len()) {
            return Err(self.fail(format!("{name}: index {bad} is out of range: the primitive has {} vertices", positions.len())));
        }
        let mesh = TriangleMesh { name: name.to_string(), positions, normals, uvs, triangles };
        mesh.validate().map_err(|m| self.fail(format!("{name}: {m}")))?;
        let transform = crate::geometry::Transform::from_matrix(*world).ok_or_else(|| self.fail(format!("{name}: its node's transform is singular")))?;
        Ok(ModelPart { mesh: mesh.transformed(&transform), material: prim.material().index() })
    }

    /// The bytes an accessor covers, checked against its view and buffer:
    /// `(data, offset of element 0, stride)`.
    fn span(&self, a: &gltf::Accessor<'_>, name: &str, what: &str) -> Result<(&[u8], usize, usize), ImportError> {
        if a.sparse().is_some() {
            return Err(self.fail(format!("{name}: {what} uses a sparse accessor, which Luxel does not read")));
        }
        let view = a.view().ok_or_else(|| self.fail(format!("{name}: {what} accessor {} has no buffer view", a.index())))?;
        let data = &self.buffers[view.buffer().index()];
        let size = a.size();
        let stride = view.stride().unwrap_or(size).max(size);
        let start = view.offset().checked_add(a.offset());
        let end = a.count().checked_sub(1).map_or(Some(0), |n| n.checked_mul(stride).and_then(|x| x.checked_add(size)));
        let (Some(start), Some(len)) = (start, end) else { return Err(self.fail(format!("{name}: {what} accessor {} overflows", a.index()))) };
        let view_end = view.offset() + view.length();
        if a.offset() + len > view.length() || view_end > data.len() || start + len > data.len() {
            return Err(self.fail(format!("{name}: {what} accessor {} reaches beyond its buffer view or buffer", a.index())));
        }
        Ok((data, start, stride))
    }

    fn floats<const N: usize>(&self, a: &gltf::Accessor<'_>, name: &str, what: &str) -> Result<Vec<[f32; N]>, ImportError> {
        use gltf::accessor::DataType;
        let dims = a.dimensions().multiplicity();
        if dims != N {
            return Err(self.fail(format!("{name}: {what} has {dims} components, expected {N}")));
        }
        let (data, start, stride) = self.span(a, name, what)?;
        let (ty, norm) = (a.data_type(), a.normalized());
        let comp = ty.size();
        let read = |b: &[u8]| -> Option<f32> {
            Some(match (ty, norm) {
                (DataType::F32, _) => f32::from_le_bytes(b.try_into().ok()?),
                (DataType::U8, true) => f32::from(b[0]) / 255.0,
                (DataType::U16, true) => f32::from(u16::from_le_bytes(b.try_into().ok()?)) / 65535.0,
                (DataType::I8, true) => (f32::from(b[0] as i8) / 127.0).max(-1.0),
                (DataType::I16, true) => (f32::from(i16::from_le_bytes(b.try_into().ok()?)) / 32767.0).max(-1.0),
                _ => return None,
            })
        };
        // Bounded by the buffer's size, whatever `count` the file claims.
        let mut out = Vec::with_capacity(a.count().min(data.len()));
        for e in 0..a.count() {
            let mut v = [0f32; N];
            for (k, x) in v.iter_mut().enumerate() {
                let at = start + e * stride + k * comp;
                *x = read(&data[at..at + comp]).ok_or_else(|| self.fail(format!("{name}: {what} has component type {ty:?}{}, which glTF does not allow there", if norm { " (normalized)" } else { "" })))?;
            }
            if !v.iter().all(|x| x.is_finite()) {
                return Err(self.fail(format!("{name}: {what} element {e} is not finite: {v:?}")));
            }
            out.push(v);
        }
        Ok(out)
    }

    fn indices(&self, a: &gltf::Accessor<'_>, name: &str) -> Result<Vec<u32>, ImportError> {
        use gltf::accessor::DataType;
        if a.dimensions().multiplicity() != 1 {
            return Err(self.fail(format!("{name}: indices must be scalars")));
        }
        let (data, start, stride) = self.span(a, name, "indices")?;
        let ty = a.data_type();
        (0..a.count())
            .map(|e| {
                let at = start + e * stride;
                Ok(match ty {
                    DataType::U8 => u32::from(data[at]),
                    DataType::U16 => u32::from(u16::from_le_bytes([data[at], data[at + 1]])),
                    DataType::U32 => u32::from_le_bytes([data[at], data[at + 1], data[at + 2], data[at + 3]]),
                    _ => return Err(self.fail(format!("{name}: indices have component type {ty:?}; glTF allows unsigned byte, short or int"))),
                })
            })
            .collect()
    }

    fn light(&self, index: usize, world: &Mat4) -> Result<Light, ImportError> {
        use gltf::json::extensions::scene::khr_lights_punctual::Type;
        use gltf::json::validation::Checked;
        let lights = self.doc.as_json().extensions.as_ref().and_then(|e| e.khr_lights_punctual.as_ref()).map(|k| &k.lights);
        let l = lights.and_then(|l| l.get(index)).ok_or_else(|| self.fail(format!("light {index} does not exist")))?;
        let name = l.name.clone().unwrap_or_else(|| format!("light {index}"));
        let bad = |m: String| self.fail(format!("light {index} (\"{name}\"): {m}"));
        let [r, g, b] = l.color;
        let color = Color::new(r.into(), g.into(), b.into());
        if !color.is_finite() || color.min_element() < 0.0 {
            return Err(bad(format!("color {:?} must be finite and ≥ 0", l.color)));
        }
        if !(l.intensity.is_finite() && l.intensity >= 0.0) {
            return Err(bad(format!("intensity {} must be finite and ≥ 0", l.intensity)));
        }
        let range = match l.range {
            Some(r) if !(r.is_finite() && r > 0.0) => return Err(bad(format!("range {r} must be > 0"))),
            r => r.map(f64::from),
        };
        let position = world.transform_point3(Vec3::ZERO);
        let direction = world.transform_vector3(Vec3::NEG_Z).try_normalize().ok_or_else(|| bad("its node's transform collapses the −Z axis".into()))?;
        let falloff = DistanceFalloff { curve: FalloffCurve::InverseSquare, range };
        let kind = match l.type_ {
            Checked::Valid(Type::Directional) => LightKind::Directional(DirectionalLight { direction }),
            Checked::Valid(Type::Point) => LightKind::Point(PointLight { position, falloff }),
            Checked::Valid(Type::Spot) => {
                let spot = l.spot.as_ref().ok_or_else(|| bad("a spot light needs a `spot` object".into()))?;
                let (inner, outer) = (f64::from(spot.inner_cone_angle), f64::from(spot.outer_cone_angle));
                if !(inner >= 0.0 && inner < outer && outer <= std::f64::consts::FRAC_PI_2) {
                    return Err(bad(format!("cone angles must satisfy 0 ≤ innerConeAngle < outerConeAngle ≤ π/2, got {inner} and {outer}")));
                }
                LightKind::Spot(SpotLight::new(position, direction, inner, outer, ConeCurve::Gltf, falloff))
            }
            Checked::Invalid => return Err(bad("its type must be \"directional\", \"point\" or \"spot\"".into())),
        };
        Ok(Light { name, color, intensity: f64::from(l.intensity) / LUMENS_PER_WATT, shadows: true, spectrum: None, moves: None, kind })
    }
}

fn camera(cam: &gltf::Camera<'_>, world: &Mat4) -> Option<Camera> {
    let position = world.transform_point3(Vec3::ZERO);
    let forward = world.transform_vector3(Vec3::NEG_Z);
    let up = (*world * Vec4::new(0.0, 1.0, 0.0, 0.0)).truncate();
    let projection = match cam.projection() {
        gltf::camera::Projection::Perspective(p) => Projection::Perspective { fov: f64::from(p.yfov()).clamp(1e-3, 3.1) },
        gltf::camera::Projection::Orthographic(o) => Projection::Orthographic { height: 2.0 * f64::from(o.ymag()).abs().max(1e-6) },
    };
    Camera::new(position, position + forward, up, projection)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_image_with_neither_uri_nor_buffer_view_is_refused_not_a_panic() {
        // The shape of a crash the fuzzer found (fuzz/ gltf target): a
        // material's base colour texture whose image has no source.
        let json = r#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[]}],
            "materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}],
            "textures":[{"source":0}],"images":[{"mimeType":"image/png"}]}"#;
        let model = parse(json.as_bytes(), Path::new("no-source.gltf"), &crate::scene::files::Disk).expect("the model loads, without the texture");
        assert!(model.warnings.iter().any(|w| w.contains("neither a `uri` nor a `bufferView`")), "{:?}", model.warnings);
        assert!(model.textures.is_empty());
    }

    #[test]
    fn images_the_gltf_crate_would_unwrap_are_refused_not_a_panic() {
        // Two more shapes of fuzzer crashes: a bufferView past the end, and
        // a bufferView image without a mimeType.
        for (image, says) in [(r#"{"bufferView":7,"mimeType":"image/png"}"#, "bufferView 7 does not exist"), (r#"{"bufferView":0}"#, "no `mimeType`")] {
            let json = format!(
                r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[]}}],"buffers":[{{"byteLength":4,"uri":"data:application/octet-stream;base64,AAAAAA=="}}],
                "bufferViews":[{{"buffer":0,"byteLength":4}}],"materials":[{{"pbrMetallicRoughness":{{"baseColorTexture":{{"index":0}}}}}}],
                "textures":[{{"source":0}}],"images":[{image}]}}"#
            );
            // Refused by the glTF validation (a view past the end) or by Luxel, never a panic.
            match parse(json.as_bytes(), Path::new("views.gltf"), &crate::scene::files::Disk) {
                Ok(model) => assert!(model.warnings.iter().any(|w| w.contains(says)), "{says}: {:?}", model.warnings),
                Err(e) => assert!(e.to_string().contains("bufferView"), "{e}"),
            }
        }
    }

    #[test]
    fn a_position_accessor_past_the_end_is_refused_not_a_panic() {
        // Another crash the fuzzer found: the gltf crate's validation panicked.
        let json = r#"{"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":1}}]}],"accessors":[]}"#;
        let Err(e) = parse(json.as_bytes(), Path::new("past.gltf"), &crate::scene::files::Disk) else { panic!("a missing POSITION accessor was accepted") };
        assert!(e.to_string().contains("POSITION accessor 1 does not exist"), "{e}");
    }
}
