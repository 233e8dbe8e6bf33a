//! `[materials.NAME]`: colours, models, textures; objects' references to them.

use super::*;

impl Reader<'_> {
    pub(super) fn materials(&mut self, node: &Node, base: &Path, textures: &mut Vec<Texture>) -> Vec<Material> {
        let Value::Table(entries) = &node.value else {
            self.err(&node.span, format!("`materials` must be a table of named materials, found {}", node.value.type_name()), Some("write each as [materials.NAME]".into()));
            return Vec::new();
        };
        let mut out = Vec::new();
        for e in entries {
            let what = format!("[materials.{}]", e.key);
            let Some(f) = self.table(&e.node, &what, MATERIAL_KEYS, &[]) else { continue };
            let d = Material::default();
            let model = self.choice(&f, "specular_model", &["phong", "blinn-phong"]).map(|s| {
                if s == "phong" { SpecularModel::Phong } else { SpecularModel::BlinnPhong }
            });
            let (ior, dispersion) = self.ior(&f, d.ior);
            out.push(Material {
                name: e.key.clone(),
                ambient: self.color(&f, "ambient").unwrap_or(d.ambient),
                diffuse: self.color(&f, "diffuse").unwrap_or(d.diffuse),
                specular: self.color(&f, "specular").unwrap_or(d.specular),
                shininess: self.number_where(&f, "shininess", |s| s >= 0.0, "≥ 0").unwrap_or(d.shininess),
                specular_model: model.unwrap_or(d.specular_model),
                two_sided: self.boolean(&f, "two_sided").unwrap_or(d.two_sided),
                emission: self.color(&f, "emission").unwrap_or(d.emission),
                reflectivity: self.color(&f, "reflectivity").unwrap_or(d.reflectivity),
                transmission: self.color(&f, "transmission").unwrap_or(d.transmission),
                ior,
                dispersion,
                fresnel: self.boolean(&f, "fresnel").unwrap_or(d.fresnel),
                absorption: self.color(&f, "absorption").unwrap_or(d.absorption),
                two_sided_emission: self.boolean(&f, "two_sided_emission").unwrap_or(d.two_sided_emission),
                model: self.model(&f),
                ambient_texture: self.texture(&f, "ambient_texture", base, textures),
                diffuse_texture: self.texture(&f, "diffuse_texture", base, textures),
                specular_texture: self.texture(&f, "specular_texture", base, textures),
            });
        }
        out
    }

    /// The `model` key with its `roughness` and `metallic`.
    pub(super) fn model(&mut self, f: &Fields<'_>) -> Model {
        let unit = "in [0, 1]";
        let roughness = self.number_where(f, "roughness", |r| (0.0..=1.0).contains(&r), unit).unwrap_or(0.5);
        let metallic = self.number_where(f, "metallic", |m| (0.0..=1.0).contains(&m), unit).unwrap_or(0.0);
        match self.choice(f, "model", &["classic", "ggx", "gltf"]) {
            Some("ggx") => Model::Ggx { roughness },
            Some("gltf") => Model::Gltf { metallic, roughness },
            _ => Model::Classic,
        }
    }

    /// A texture key: a file name, `{ file, wrap, srgb }` or
    /// `{ checker = [c1, c2], scale, space }`; its index in `textures`.
    pub(super) fn texture(&mut self, f: &Fields<'_>, key: &str, base: &Path, textures: &mut Vec<Texture>) -> Option<u32> {
        let node = f.get(key)?;
        let what = format!("`{key}` of {}", f.what);
        let tex = match &node.value {
            Value::Str(file) => self.image_texture(node, &what, &base.join(file), true, Wrap::Repeat)?,
            Value::Table(entries) => {
                if entries.iter().any(|e| e.key == "checker") {
                    let t = self.table(node, &what, &["checker", "scale", "space"], &[])?;
                    let colors = match t.get("checker").map(|n| &n.value) {
                        Some(Value::Array(items)) if items.len() == 2 => {
                            let mut cs = [Color::ZERO; 2];
                            for (k, item) in items.iter().enumerate() {
                                let one = [Entry { key: "checker".into(), key_span: item.span.clone(), node: item.clone() }];
                                let fields = Fields { entries: &one, span: item.span.clone(), what: what.clone() };
                                cs[k] = self.color(&fields, "checker")?;
                            }
                            cs
                        }
                        _ => {
                            self.err(&node.span, format!("{what}: `checker` must be two colours"), Some("for example checker = [\"#ffffff\", \"#202020\"]".into()));
                            return None;
                        }
                    };
                    let scale = self.number_where(&t, "scale", |s| s > 0.0, "> 0 (squares per unit)").unwrap_or(1.0);
                    let space = match self.choice(&t, "space", &["uv", "world"]) {
                        Some("world") => CheckerSpace::World,
                        _ => CheckerSpace::Uv,
                    };
                    Texture::Checker(Checker { colors, scale, space })
                } else {
                    let t = self.table(node, &what, &["file", "wrap", "srgb"], &[])?;
                    let Some(file) = self.string(&t, "file") else {
                        self.missing(&t, "file", "\"wood.png\"");
                        return None;
                    };
                    let wrap = if self.choice(&t, "wrap", &["repeat", "clamp"]) == Some("clamp") { Wrap::Clamp } else { Wrap::Repeat };
                    let srgb = self.boolean(&t, "srgb").unwrap_or(true);
                    self.image_texture(node, &what, &base.join(file), srgb, wrap)?
                }
            }
            other => {
                self.err(&node.span, format!("{what} must be an image file name or a table, found {}", other.type_name()), Some(format!("for example `{key} = \"wood.png\"`")));
                return None;
            }
        };
        textures.push(tex);
        Some(textures.len() as u32 - 1)
    }

    pub(super) fn image_texture(&mut self, node: &Node, what: &str, path: &Path, srgb: bool, wrap: Wrap) -> Option<Texture> {
        match self.files.read(path).map_err(|e| format!("cannot read the image: {e}")).and_then(|bytes| ImageTexture::from_file(path, &bytes, srgb, wrap)) {
            Ok(t) => Some(Texture::Image(t)),
            Err(e) => {
                self.err(&node.span, format!("{what}: {}: {e}", path.display()), Some("image files are found relative to the scene file; PNG, JPEG and EXR are read".into()));
                None
            }
        }
    }

    pub(super) fn default_material(&mut self, materials: &mut Vec<Material>) -> usize {
        if let Some(i) = materials.iter().position(|m| m.name == "default") {
            return i;
        }
        materials.push(Material::default());
        materials.len() - 1
    }

    /// The material an object names, by index; objects without one get
    /// the default material (added once).
    pub(super) fn material_ref(&mut self, f: &Fields<'_>, materials: &mut Vec<Material>) -> Option<usize> {
        let Some(node) = f.get("material") else {
            return Some(self.default_material(materials));
        };
        let name = self.string(f, "material")?;
        if let Some(i) = materials.iter().position(|m| m.name == name) {
            return Some(i);
        }
        let names: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
        let help = match closest(name, &names) {
            Some(s) => format!("did you mean \"{s}\"?"),
            None if names.is_empty() => format!("no materials are defined; add a [materials.{name}] table"),
            None => format!("the materials defined are: {}", names.join(", ")),
        };
        self.err(&node.span, format!("unknown material \"{name}\" in {}", f.what), Some(help));
        None
    }
}
