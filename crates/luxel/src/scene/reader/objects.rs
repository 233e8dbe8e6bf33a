//! `[[objects]]`: shapes, mesh files and transforms.

use super::*;

impl Reader<'_> {
    pub(super) fn object(&mut self, node: &Node, index: usize, base: &Path, out: &mut Built) -> Option<()> {
        let kind = self.kind(node, &format!("objects[{index}]"), SHAPE_TYPES)?;
        let mut allowed = OBJECT_KEYS.to_vec();
        allowed.extend_from_slice(shape_keys(kind));
        let elsewhere: Vec<(&str, &str)> = SHAPE_TYPES
            .iter()
            .filter(|k| **k != kind)
            .flat_map(|k| shape_keys(k).iter().map(move |key| (*key, *k)))
            .filter(|(key, _)| !allowed.contains(key))
            .map(|(key, k)| (key, match k { "sphere" => "spheres", "plane" => "planes", "quad" => "quads", "triangle" => "triangles", "mesh" => "meshes", _ => "boxes" }))
            .collect();
        let what = format!("objects[{index}] ({kind})");
        let f = self.table(node, &what, &allowed, &elsewhere)?;
        let keyframed = matches!(f.get("transform").map(|n| &n.value), Some(Value::Array(_)));
        let (transform, motion) = match f.get("transform") {
            Some(n) if keyframed => (Some(None), self.motion(n, &what)),
            Some(n) => (self.transform(n, &what).map(Some), None),
            None => (Some(None), None),
        };
        let name = self.string(&f, "name").map_or_else(|| format!("{kind} #{index}"), str::to_string);
        if kind == "mesh" {
            if keyframed && motion.is_none() {
                return None;
            }
            return self.mesh_object(&f, name, transform?, motion, base, out);
        }
        let shape = self.shape(&f, kind);
        let material = self.material_ref(&f, &mut out.materials);
        if keyframed && motion.is_none() {
            return None;
        }
        out.objects.push(Object { name, shape: shape?, material: material?, transform: transform?, motion });
        Some(())
    }

    /// A `type = "mesh"` entry: one object per part of the model file.
    /// A keyframed `motion` makes each part a moving mesh (an instance in
    /// its own space).
    pub(super) fn mesh_object(&mut self, f: &Fields<'_>, name: String, transform: Option<Transform>, motion: Option<Motion>, base: &Path, out: &mut Built) -> Option<()> {
        let Some(file_node) = f.get("file") else {
            self.missing(f, "file", "\"models/bunny.ply\"");
            return None;
        };
        let file = self.string(f, "file")?;
        let path = base.join(file);
        let override_material = if f.get("material").is_some() { Some(self.material_ref(f, &mut out.materials)?) } else { None };
        let model = match crate::scene::import::load_with(&path, self.files) {
            Ok(m) => m,
            Err(e) => {
                let at = e.position.map_or(String::new(), |(l, c)| format!(":{l}:{c}"));
                self.err(&file_node.span, format!("cannot load the mesh file {}{at}: {}", e.file, e.message), (!self.files.is_file(&path)).then(|| "mesh files are found relative to the scene file".to_string()));
                return None;
            }
        };
        out.warnings.extend(model.warnings.iter().cloned());
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let first_material = out.materials.len();
        let tex_base = out.textures.len() as u32;
        out.textures.extend(model.textures.iter().cloned());
        let shift = |t: Option<u32>| t.map(|i| i + tex_base);
        for m in &model.materials {
            out.materials.push(Material {
                name: format!("{stem}/{}", m.name),
                ambient_texture: shift(m.ambient_texture),
                diffuse_texture: shift(m.diffuse_texture),
                specular_texture: shift(m.specular_texture),
                ..m.clone()
            });
        }
        let default = self.default_material(&mut out.materials);
        for part in model.parts {
            let material = override_material.unwrap_or_else(|| part.material.map_or(default, |i| first_material + i));
            let mesh = match &transform {
                Some(t) => part.mesh.transformed(t),
                None => part.mesh,
            };
            let object = out.objects.len() as u32;
            if let Some(m) = &motion {
                let instance = match crate::scene::instance::Instance::new(&mesh) {
                    Ok(i) => i,
                    Err(m) => {
                        self.err(&file_node.span, m, None);
                        return None;
                    }
                };
                let r = crate::geometry::InstanceRef { index: out.instances.len() as u32, bounds: instance.bounds(), smooth: !mesh.normals.is_empty(), triangles: mesh.triangles.len() as u32 };
                out.instances.push(instance);
                out.objects.push(Object { name: format!("{name}: {}", mesh.name), shape: Shape::Instance(r), material, transform: None, motion: Some(m.clone()) });
                continue;
            }
            let range = match out.meshes.add(&mesh, object) {
                Ok(r) => r,
                Err(m) => {
                    self.err(&file_node.span, m, None);
                    return None;
                }
            };
            out.objects.push(Object { name: format!("{name}: {}", mesh.name), shape: Shape::Mesh(range), material, transform: None, motion: None });
        }
        for mut light in model.lights {
            if let Some(t) = &transform {
                light = light.transformed(t);
            }
            if let Some(m) = &motion {
                light.moves = Some(Box::new(crate::lights::LightMoves { position: None, direction: None, carried: Some(m.clone()) }));
            }
            out.lights.push(light);
        }
        Some(())
    }

    pub(super) fn shape(&mut self, f: &Fields<'_>, kind: &str) -> Option<Shape> {
        let span = f.span.clone();
        match kind {
            "sphere" => {
                let center = self.vec3(f, "center").unwrap_or(Vec3::ZERO);
                let radius = self.number_where(f, "radius", |r| r > 0.0, "> 0 (metres)")?;
                Some(Shape::Sphere(Sphere { center, radius }))
            }
            "plane" => {
                let point = self.vec3(f, "point").unwrap_or(Vec3::ZERO);
                let normal = if f.get("normal").is_some() { self.direction(f, "normal")? } else { Vec3::Y };
                Some(Shape::Plane(Plane { point, normal }))
            }
            "quad" => {
                let origin = self.required_vec3(f, "origin");
                let edge_u = self.required_vec3(f, "edge_u");
                let edge_v = self.required_vec3(f, "edge_v");
                let (origin, edge_u, edge_v) = (origin?, edge_u?, edge_v?);
                if edge_u.cross(edge_v).length_squared() == 0.0 {
                    self.err(&span, format!("{}: `edge_u` and `edge_v` are parallel (or zero), so the quad has no area", f.what), Some("give two edges that span a parallelogram".into()));
                    return None;
                }
                Some(Shape::Quad(Quad::new(origin, edge_u, edge_v)))
            }
            "triangle" => {
                let a = self.required_vec3(f, "a");
                let b = self.required_vec3(f, "b");
                let c = self.required_vec3(f, "c");
                let (a, b, c) = (a?, b?, c?);
                if (b - a).cross(c - a).length_squared() == 0.0 {
                    self.err(&span, format!("{}: the corners are collinear, so the triangle has no area", f.what), None);
                    return None;
                }
                Some(Shape::Triangle(Triangle { a, b, c }))
            }
            _ => {
                let min = self.required_vec3(f, "min");
                let max = self.required_vec3(f, "max");
                let (min, max) = (min?, max?);
                if !min.cmplt(max).all() {
                    let at = f.get("max").map_or(span, |n| n.span.clone());
                    self.err(&at, format!("{}: every component of `max` must exceed `min`'s, got min {min} and max {max}", f.what), None);
                    return None;
                }
                Some(Shape::Cuboid(Cuboid { min, max }))
            }
        }
    }

    pub(super) fn transform(&mut self, node: &Node, owner: &str) -> Option<Transform> {
        let f = self.table(node, &format!("the transform of {owner}"), TRANSFORM_KEYS, &[])?;
        if let Some(m) = f.get("matrix") {
            if let Some(other) = ["translate", "rotate", "scale"].iter().find(|k| f.get(k).is_some()) {
                self.err(&m.span, format!("{}: `matrix` cannot be combined with `{other}`", f.what), Some("give either a 4×4 matrix or translate/rotate/scale".into()));
                return None;
            }
            let rows = self.matrix_rows(m, &f, "matrix")?;
            let mat = Mat4::from_cols_array_2d(&rows).transpose();
            if mat.row(3) != crate::math::Vec4::new(0.0, 0.0, 0.0, 1.0) {
                self.err(&m.span, format!("{}: the last row of `matrix` must be [0, 0, 0, 1] (an affine transform)", f.what), None);
                return None;
            }
            let t = Transform::from_matrix(mat);
            if t.is_none() {
                self.err(&m.span, format!("{}: `matrix` is singular (not invertible)", f.what), None);
            }
            return t;
        }
        let scale = match f.get("scale").map(|n| &n.value) {
            Some(Value::Int(_) | Value::Float(_)) => self.number(&f, "scale").map(Vec3::splat),
            Some(_) => self.vec3(&f, "scale"),
            None => Some(Vec3::ONE),
        };
        let rotate = self.vec3(&f, "rotate").unwrap_or(Vec3::ZERO);
        let translate = self.vec3(&f, "translate").unwrap_or(Vec3::ZERO);
        let scale = scale?;
        let t = Transform::from_srt(scale, rotate, translate);
        if t.is_none() {
            let span = f.get("scale").map_or(f.span.clone(), |n| n.span.clone());
            self.err(&span, format!("{}: a zero scale flattens the object", f.what), Some("every scale component must be non-zero".into()));
        }
        t
    }

    pub(super) fn matrix_rows(&mut self, m: &Node, f: &Fields<'_>, key: &str) -> Option<[[f64; 4]; 4]> {
        let want = "4 rows of 4 numbers";
        let Value::Array(rows) = &m.value else {
            self.type_error(m, key, f, want, "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]");
            return None;
        };
        if rows.len() != 4 {
            self.err(&m.span, format!("`{key}` of {} must have 4 rows, found {}", f.what, rows.len()), None);
            return None;
        }
        let mut out = [[0.0; 4]; 4];
        for (i, row) in rows.iter().enumerate() {
            let v = self.numbers(row, key, f, 4, "a row of 4 numbers", "[1, 0, 0, 0]")?;
            out[i].copy_from_slice(&v);
        }
        Some(out)
    }
}
