//! The `[render]` table (with the rasteriser's keys) and the `[camera]`.

use super::*;

impl Reader<'_> {
    pub(super) fn render(&mut self, node: &Node) -> Option<RenderSettings> {
        let f = self.table(node, "[render]", RENDER_KEYS, &[])?;
        let d = RenderSettings::default();
        let max_side = i64::from(MAX_SIDE);
        let width = self.integer(&f, "width", 1, max_side).map_or(d.width, |v| v as u32);
        let height = self.integer(&f, "height", 1, max_side).map_or(d.height, |v| v as u32);
        if let Err(message) = check_image_size(width, height) {
            self.err(&f.get("height").map_or(f.span.clone(), |n| n.span.clone()), message, Some("lower width or height".into()));
        }
        let integrator = self.choice(&f, "integrator", &["phong", "whitted", "path", "raster"]).map(|s| match s {
                "whitted" => IntegratorKind::Whitted,
                "path" => IntegratorKind::Path,
                "raster" => IntegratorKind::Raster,
                _ => IntegratorKind::Phong,
            });
        let filter = self.choice(&f, "filter", &["box", "tent"]).map(|s| if s == "tent" { PixelFilter::Tent } else { PixelFilter::Box });
        let tonemap = self.choice(&f, "tonemap", &["clamp", "reinhard", "aces"]).map(|s| match s {
            "reinhard" => Tonemap::Reinhard,
            "aces" => Tonemap::Aces,
            _ => Tonemap::Clamp,
        });
        Some(RenderSettings {
            width,
            height,
            spp: self.integer(&f, "spp", 1, i64::from(MAX_SPP)).map_or(d.spp, |v| v as u32),
            seed: self.integer(&f, "seed", 0, i64::MAX).map_or(d.seed, |v| v as u64),
            integrator: integrator.unwrap_or(d.integrator),
            background: self.color(&f, "background").unwrap_or(d.background),
            filter: filter.unwrap_or(d.filter),
            exposure: self.number(&f, "exposure").unwrap_or(d.exposure),
            tonemap: tonemap.unwrap_or(d.tonemap),
            max_depth: self.integer(&f, "max_depth", 1, 64).map_or(d.max_depth, |v| v as u32),
            transmissive_shadows: self.boolean(&f, "transmissive_shadows").unwrap_or(d.transmissive_shadows),
            rr_depth: self.integer(&f, "rr_depth", 1, 1024).map_or(d.rr_depth, |v| v as u32),
            sampler: match self.choice(&f, "sampler", &["sobol", "independent"]) {
                Some("independent") => crate::sampling::SamplerKind::Independent,
                _ => d.sampler,
            },
            light_sampler: self.choice(&f, "light_sampler", &crate::lights::LightSampler::NAMES).and_then(crate::lights::LightSampler::named).unwrap_or(d.light_sampler),
            spectral: self.spectral(&f, integrator.unwrap_or(d.integrator)),
            raster: self.raster_settings(&f),
        })
    }

    /// `spectral`, which only the `path` integrator takes.
    fn spectral(&mut self, f: &Fields<'_>, integrator: IntegratorKind) -> bool {
        let spectral = self.boolean(f, "spectral").unwrap_or(false);
        if spectral && integrator != IntegratorKind::Path {
            let span = f.get("spectral").map(|n| n.span.clone()).unwrap_or_default();
            self.err(&span, format!("`spectral` renders with the path integrator, not {}", integrator.name()), Some("set integrator = \"path\" (or --integrator path) for a spectral render".into()));
        }
        spectral
    }

    /// `[camera] shutter = [open, close]`, seconds.
    fn shutter(&mut self, f: &Fields<'_>) -> [f64; 2] {
        let Some(node) = f.get("shutter") else { return [0.0; 2] };
        let Some(v) = self.numbers(node, "shutter", f, 2, "[open, close] in seconds", "[0, 0.02]") else { return [0.0; 2] };
        if v[1] < v[0] {
            self.err(&node.span, format!("`shutter` of {} closes before it opens ({} < {})", f.what, v[1], v[0]), Some("write [open, close] with close ≥ open".into()));
            return [0.0; 2];
        }
        [v[0], v[1]]
    }

    pub(super) fn raster_settings(&mut self, f: &Fields<'_>) -> crate::scene::raster_settings::RasterSettings {
        use crate::scene::raster_settings::Shading;
        let d = crate::scene::raster_settings::RasterSettings::default();
        let msaa = self.integer(f, "msaa", 1, 4).map(|v| v as u32);
        if let (Some(m), Some(node)) = (msaa, f.get("msaa")) {
            if m != 1 && m != 4 {
                self.err(&node.span, format!("`msaa` of {} must be 1 or 4 samples per pixel, found {m}", f.what), Some("write msaa = 4 for 4× multisampling".into()));
            }
        }
        crate::scene::raster_settings::RasterSettings {
            shading: match self.choice(f, "shading", &["flat", "gouraud", "phong"]) {
                Some("flat") => Shading::Flat,
                Some("gouraud") => Shading::Gouraud,
                Some(_) => Shading::Phong,
                None => d.shading,
            },
            shadow_maps: self.boolean(f, "shadow_maps").unwrap_or(d.shadow_maps),
            shadow_map_size: self.integer(f, "shadow_map_size", 16, 16384).map_or(d.shadow_map_size, |v| v as u32),
            msaa: msaa.filter(|m| *m == 1 || *m == 4).unwrap_or(d.msaa),
            glsl_exact: self.boolean(f, "glsl_exact").unwrap_or(d.glsl_exact),
            sphere_stacks: self.integer(f, "sphere_stacks", 2, 4096).map_or(d.sphere_stacks, |v| v as u32),
        }
    }

    pub(super) fn camera(&mut self, node: &Node) -> Option<Camera> {
        let kind = match node.value {
            Value::Table(ref t) => t.iter().find(|e| e.key == "type").map(|e| &e.node),
            _ => None,
        };
        let has = |key: &str| matches!(node.value, Value::Table(ref t) if t.iter().any(|e| e.key == key));
        let kind = match kind.map(|n| &n.value) {
            Some(Value::Str(s)) if s == "orthographic" => "orthographic",
            Some(Value::Str(s)) if s == "matrices" => "matrices",
            _ if has("view") || has("projection") => "matrices",
            _ => "perspective",
        };
        let (allowed, elsewhere): (&[&str], &[(&str, &str)]) = match kind {
            "orthographic" => (ORTHOGRAPHIC_KEYS, &[("fov", "perspective cameras"), ("view", "matrix cameras"), ("projection", "matrix cameras")]),
            "matrices" => (MATRIX_CAMERA_KEYS, &[("position", "perspective and orthographic cameras (a matrix camera's eye is in `view`)"), ("look_at", "perspective and orthographic cameras"), ("up", "perspective and orthographic cameras"), ("fov", "perspective cameras (a matrix camera's is in `projection`)"), ("height", "orthographic cameras"), ("near", "perspective and orthographic cameras (a matrix camera's are in `projection`)"), ("far", "perspective and orthographic cameras (a matrix camera's are in `projection`)")]),
            _ => (PERSPECTIVE_KEYS, &[("height", "orthographic cameras (the image height is [render] height)"), ("view", "matrix cameras"), ("projection", "matrix cameras")]),
        };
        let f = self.table(node, &format!("[camera] ({kind})"), allowed, elsewhere)?;
        self.choice(&f, "type", &["perspective", "orthographic", "matrices"]);
        if kind == "matrices" {
            let (Some(v), Some(p)) = (f.get("view"), f.get("projection")) else {
                self.err(&f.span, format!("{} needs both `view` and `projection`", f.what), Some("give both 4×4 matrices (row-major, column vectors), or a position, look_at and fov".into()));
                return None;
            };
            let view = Mat4::from_cols_array_2d(&self.matrix_rows(v, &f, "view")?).transpose();
            let projection = Mat4::from_cols_array_2d(&self.matrix_rows(p, &f, "projection")?).transpose();
            let shutter = self.shutter(&f);
            let camera = Camera::from_matrices(view, projection).map(|mut c| {
                c.shutter = shutter;
                c
            });
            if camera.is_none() {
                self.err(&f.span, format!("{}: `projection · view` is singular, so no ray can be cast through the pixels", f.what), Some("check the matrices are row-major with the translation in the last column".into()));
            }
            return camera;
        }
        let (position, position_track, position_ok) = self.vec3_or_track(&f, "position");
        let (look_at, look_at_track, look_ok) = self.vec3_or_track(&f, "look_at");
        if !(position_ok && look_ok) {
            return None;
        }
        let position = position.unwrap_or(Vec3::new(0.0, 0.0, 5.0));
        let look_at = look_at.unwrap_or(Vec3::ZERO);
        let moves = (position_track.is_some() || look_at_track.is_some()).then(|| Box::new(crate::camera::CameraMoves { position: position_track, look_at: look_at_track }));
        let up = self.direction(&f, "up").unwrap_or(Vec3::Y);
        let projection = if kind == "orthographic" {
            Projection::Orthographic { height: self.number_where(&f, "height", |h| h > 0.0, "> 0 (metres seen vertically)").unwrap_or(2.0) }
        } else {
            let fov = self.number_where(&f, "fov", |v| v > 0.0 && v < 180.0, "between 0 and 180 degrees (exclusive)").unwrap_or(45.0);
            Projection::Perspective { fov: fov.to_radians() }
        };
        let near = self.number_where(&f, "near", |v| v > 0.0, "> 0 (metres)").unwrap_or(0.01);
        let far = self.number_where(&f, "far", |v| v > near, "greater than `near` (metres)").unwrap_or(1e4_f64.max(2.0 * near));
        let shutter = self.shutter(&f);
        let camera = Camera::new(position, look_at, up, projection).map(|c| {
            let mut c = c.with_clip(near, far);
            c.shutter = shutter;
            c.moves = moves;
            c
        });
        if camera.is_none() {
            let (message, help) = if (look_at - position).length_squared() == 0.0 {
                ("`look_at` equals `position`: the camera has no viewing direction", "move `look_at` away from `position`")
            } else {
                ("`up` is parallel to the viewing direction", "choose an `up` that is not along look_at − position, e.g. [0, 1, 0] or [0, 0, -1]")
            };
            self.err(&f.span, format!("{message} in {}", f.what), Some(help.into()));
        }
        camera
    }
}
