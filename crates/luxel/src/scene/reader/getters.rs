//! Typed getters: a key's value as a number, integer, boolean, string,
//! choice, vector, direction or colour, each with the error that says
//! what was found and what would be right.

use super::*;

impl Reader<'_> {
    pub(super) fn type_error(&mut self, node: &Node, key: &str, f: &Fields<'_>, want: &str, example: &str) {
        self.err(
            &node.span,
            format!("`{key}` of {} must be {want}, found {}", f.what, node.value.type_name()),
            Some(format!("for example `{key} = {example}`")),
        );
    }

    pub(super) fn finite(&mut self, node: &Node, key: &str, f: &Fields<'_>) -> Option<f64> {
        let v = match node.value {
            Value::Int(i) => i as f64,
            Value::Float(x) => x,
            _ => return None,
        };
        if v.is_finite() {
            Some(v)
        } else {
            self.err(&node.span, format!("`{key}` of {} must be a finite number, found {v}", f.what), None);
            None
        }
    }

    pub(super) fn number(&mut self, f: &Fields<'_>, key: &str) -> Option<f64> {
        let node = f.get(key)?;
        if !matches!(node.value, Value::Int(_) | Value::Float(_)) {
            self.type_error(node, key, f, "a number", "1.0");
            return None;
        }
        self.finite(node, key, f)
    }

    /// A number satisfying `ok`, described as `rule` in the message.
    pub(super) fn number_where(&mut self, f: &Fields<'_>, key: &str, ok: impl Fn(f64) -> bool, rule: &str) -> Option<f64> {
        let v = self.number(f, key)?;
        if ok(v) {
            Some(v)
        } else {
            let span = f.get(key).map(|n| n.span.clone()).unwrap_or_default();
            self.err(&span, format!("`{key}` of {} must be {rule}, got {v}", f.what), None);
            None
        }
    }

    pub(super) fn integer(&mut self, f: &Fields<'_>, key: &str, min: i64, max: i64) -> Option<i64> {
        let node = f.get(key)?;
        match node.value {
            Value::Int(i) if (min..=max).contains(&i) => Some(i),
            Value::Int(i) => {
                self.err(&node.span, format!("`{key}` of {} must be between {min} and {max}, got {i}", f.what), None);
                None
            }
            // A whole number too large for an integer reaches here as a float.
            Value::Float(x) if x.fract() == 0.0 && !(min as f64..=max as f64).contains(&x) => {
                self.err(&node.span, format!("`{key}` of {} must be between {min} and {max}, got {x:e}", f.what), None);
                None
            }
            Value::Float(x) => {
                self.err(
                    &node.span,
                    format!("`{key}` of {} must be a whole number, found {}", f.what, node.value.type_name()),
                    x.is_finite().then(|| format!("write `{key} = {}`", x.round())),
                );
                None
            }
            _ => {
                self.type_error(node, key, f, "an integer", "16");
                None
            }
        }
    }

    pub(super) fn boolean(&mut self, f: &Fields<'_>, key: &str) -> Option<bool> {
        let node = f.get(key)?;
        match node.value {
            Value::Bool(b) => Some(b),
            _ => {
                self.type_error(node, key, f, "true or false", "true");
                None
            }
        }
    }

    pub(super) fn string<'n>(&mut self, f: &Fields<'n>, key: &str) -> Option<&'n str> {
        let node = f.get(key)?;
        match &node.value {
            Value::Str(s) => Some(s),
            _ => {
                self.type_error(node, key, f, "a string", "\"name\"");
                None
            }
        }
    }

    /// A string that must be one of `choices`.
    pub(super) fn choice<'n>(&mut self, f: &Fields<'n>, key: &str, choices: &[&str]) -> Option<&'n str> {
        let s = self.string(f, key)?;
        if choices.contains(&s) {
            return Some(s);
        }
        let span = f.get(key).map(|n| n.span.clone()).unwrap_or_default();
        let list = choices.iter().map(|c| format!("\"{c}\"")).collect::<Vec<_>>().join(", ");
        let help = match closest(s, choices) {
            Some(c) => format!("did you mean \"{c}\"? (one of {list})"),
            None => format!("use one of {list}"),
        };
        self.err(&span, format!("`{key}` of {} cannot be \"{s}\"", f.what), Some(help));
        None
    }

    pub(super) fn numbers(&mut self, node: &Node, key: &str, f: &Fields<'_>, n: usize, want: &str, example: &str) -> Option<Vec<f64>> {
        let Value::Array(items) = &node.value else {
            self.type_error(node, key, f, want, example);
            return None;
        };
        if items.len() != n || !items.iter().all(|i| matches!(i.value, Value::Int(_) | Value::Float(_))) {
            self.err(
                &node.span,
                format!("`{key}` of {} must be {want}, found {} element(s)", f.what, items.len()),
                Some(format!("for example `{key} = {example}`")),
            );
            return None;
        }
        let mut out = Vec::with_capacity(n);
        for item in items {
            out.push(self.finite(item, key, f)?);
        }
        Some(out)
    }

    pub(super) fn vec3(&mut self, f: &Fields<'_>, key: &str) -> Option<Vec3> {
        let node = f.get(key)?;
        let v = self.numbers(node, key, f, 3, "an array of 3 numbers [x, y, z]", "[0, 1, 0]")?;
        Some(Vec3::new(v[0], v[1], v[2]))
    }

    /// A vector that must not be zero; returned normalised.
    pub(super) fn direction(&mut self, f: &Fields<'_>, key: &str) -> Option<Vec3> {
        let v = self.vec3(f, key)?;
        match v.try_normalize() {
            Some(d) => Some(d),
            None => {
                let span = f.get(key).map(|n| n.span.clone()).unwrap_or_default();
                self.err(&span, format!("`{key}` of {} must not be the zero vector", f.what), Some("give a direction such as [0, -1, 0]".into()));
                None
            }
        }
    }

    /// A colour: `[r, g, b]` (linear, each ≥ 0), `"#rrggbb"` (sRGB) or a grey number.
    pub(super) fn color(&mut self, f: &Fields<'_>, key: &str) -> Option<Color> {
        let node = f.get(key)?;
        let want = "a colour: [r, g, b] (linear), \"#rrggbb\" (sRGB) or a grey level";
        let c = match &node.value {
            Value::Str(s) => match parse_hex(s) {
                Some(c) => c,
                None => {
                    self.err(&node.span, format!("`{key}` of {} is not a \"#rrggbb\" colour: \"{s}\"", f.what), Some("write six hex digits, e.g. \"#33ccff\", or linear [r, g, b]".into()));
                    return None;
                }
            },
            Value::Int(_) | Value::Float(_) => Color::splat(self.finite(node, key, f)?),
            Value::Array(_) => {
                let v = self.numbers(node, key, f, 3, want, "[0.8, 0.8, 0.8]")?;
                Color::new(v[0], v[1], v[2])
            }
            _ => {
                self.type_error(node, key, f, want, "[0.8, 0.8, 0.8]");
                return None;
            }
        };
        if c.min_element() < 0.0 {
            self.err(&node.span, format!("`{key}` of {} must not be negative", f.what), Some("colour components are ≥ 0".into()));
            return None;
        }
        Some(c)
    }

    pub(super) fn missing(&mut self, f: &Fields<'_>, key: &str, example: &str) {
        self.err(&f.span, format!("{} needs `{key}`", f.what), Some(format!("add `{key} = {example}`")));
    }

    pub(super) fn required_vec3(&mut self, f: &Fields<'_>, key: &str) -> Option<Vec3> {
        if f.get(key).is_none() {
            self.missing(f, key, "[x, y, z]");
            return None;
        }
        self.vec3(f, key)
    }

    // ---- the sections ----
}
