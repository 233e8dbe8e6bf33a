//! Keyframes: an object's `transform`, a camera's `position` and
//! `look_at`, a light's `position` and `direction`, given as lists of
//! `{ time, … }` tables instead of one value.

use super::*;
use crate::geometry::Track;

impl Reader<'_> {
    /// A keyframed `transform`: `[{ time, translate, rotate, scale }, …]`.
    pub(super) fn motion(&mut self, node: &Node, owner: &str) -> Option<Motion> {
        let Value::Array(items) = &node.value else { return None };
        let what = format!("the keyframes of {owner}");
        let mut keys = Vec::with_capacity(items.len());
        for (i, item) in items.iter().enumerate() {
            let f = self.table(item, &format!("keyframe {i} of {owner}"), &["time", "translate", "rotate", "scale"], &[("matrix", "a single transform")])?;
            let Some(time) = self.number(&f, "time") else {
                if f.get("time").is_none() {
                    self.missing(&f, "time", "0.5");
                }
                return None;
            };
            let scale = match f.get("scale").map(|n| &n.value) {
                Some(Value::Int(_) | Value::Float(_)) => self.number(&f, "scale").map(Vec3::splat),
                Some(_) => self.vec3(&f, "scale"),
                None => Some(Vec3::ONE),
            }?;
            let rotate = self.vec3(&f, "rotate").unwrap_or(Vec3::ZERO);
            let translate = self.vec3(&f, "translate").unwrap_or(Vec3::ZERO);
            keys.push(crate::geometry::Keyframe::from_srt(time, scale, rotate, translate));
        }
        let motion = Motion::new(keys);
        if motion.is_none() {
            self.err(&node.span, format!("{what} must be two or more keys in increasing `time`, none with a zero scale"), Some("for example transform = [{ time = 0, translate = [0, 0, 0] }, { time = 1, translate = [1, 0, 0] }]".into()));
        }
        motion
    }

    /// A vector key given as keyframes, `[{ time = 0, value = [x, y, z] }, …]`:
    /// `None` where it is not keyframed (absent or one value), else the
    /// track, or `Err` once its error is reported.
    pub(super) fn track(&mut self, f: &Fields<'_>, key: &str) -> Option<Result<Track, ()>> {
        let node = f.get(key)?;
        let Value::Array(items) = &node.value else { return None };
        if !items.iter().any(|i| matches!(i.value, Value::Table(_))) {
            return None;
        }
        let mut keys = Vec::with_capacity(items.len());
        for (i, item) in items.iter().enumerate() {
            let Some(k) = self.table(item, &format!("keyframe {i} of `{key}` of {}", f.what), &["time", "value"], &[]) else { return Some(Err(())) };
            let (Some(time), Some(value)) = (self.number(&k, "time"), self.vec3(&k, "value")) else {
                for (name, example) in [("time", "0.5"), ("value", "[0, 1, 5]")] {
                    if k.get(name).is_none() {
                        self.missing(&k, name, example);
                    }
                }
                return Some(Err(()));
            };
            keys.push((time, value));
        }
        Some(Track::new(keys).ok_or_else(|| {
            self.err(&node.span, format!("the keyframes of `{key}` of {} must be two or more in increasing `time`", f.what), Some(format!("for example {key} = [{{ time = 0, value = [0, 1, 5] }}, {{ time = 1, value = [1, 1, 5] }}]")));
        }))
    }

    /// A light's `direction`, which may be keyframed: its still unit value
    /// (the first key's where keyframed, `[0, −1, 0]` where absent, `None`
    /// where wrong), its track, and `false` where the keyframes were refused.
    pub(super) fn direction_or_track(&mut self, f: &Fields<'_>) -> (Option<Vec3>, Option<Track>, bool) {
        match self.track(f, "direction") {
            None if f.get("direction").is_none() => (Some(Vec3::NEG_Y), None, true),
            None => (self.direction(f, "direction"), None, true),
            Some(Ok(t)) => match t.keys()[0].1.try_normalize() {
                Some(d) => (Some(d), Some(t), true),
                None => {
                    let span = f.get("direction").map(|n| n.span.clone()).unwrap_or_default();
                    self.err(&span, format!("the first keyframe of `direction` of {} is zero", f.what), Some("give a direction, e.g. [0, -1, 0]".into()));
                    (None, None, false)
                }
            },
            Some(Err(())) => (None, None, false),
        }
    }

    /// A vector key that may be keyframed: its still value (the first key's
    /// where keyframed; `None` if absent or wrong) and its track.
    pub(super) fn vec3_or_track(&mut self, f: &Fields<'_>, key: &str) -> (Option<Vec3>, Option<Track>, bool) {
        match self.track(f, key) {
            None => (self.vec3(f, key), None, true),
            Some(Ok(t)) => (Some(t.keys()[0].1), Some(t), true),
            Some(Err(())) => (None, None, false),
        }
    }
}
