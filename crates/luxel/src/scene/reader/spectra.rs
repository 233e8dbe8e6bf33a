//! The keys of wavelength: a material's dispersive `ior`, a light's
//! `temperature` or `spectrum`.

use super::*;
use crate::spectrum::named::Distribution;
use crate::spectrum::{Dispersion, Spectrum};

impl Reader<'_> {
    /// A material's `ior`: a number, a glass's name, `{ cauchy = [A, B] }`
    /// or `{ sellmeier = [B₁, B₂, B₃, C₁, C₂, C₃] }`; the index at the d
    /// line and how it varies.
    pub(super) fn ior(&mut self, f: &Fields<'_>, default: f64) -> (f64, Option<Dispersion>) {
        let Some(node) = f.get("ior") else { return (default, None) };
        let rule = "> 0 (1 = no bending, glass ≈ 1.5, water ≈ 1.33)";
        let dispersion = match &node.value {
            Value::Int(_) | Value::Float(_) => return (self.number_where(f, "ior", |n| n > 0.0, rule).unwrap_or(default), None),
            Value::Str(name) => match Dispersion::named(name) {
                Some(d) => d,
                None => {
                    let list = Dispersion::NAMES.map(|n| format!("\"{n}\"")).join(", ");
                    let help = match closest(name, &Dispersion::NAMES) {
                        Some(c) => format!("did you mean \"{c}\"? (the glasses are {list}; or give a number, {{ cauchy = [A, B] }} or {{ sellmeier = [B1, B2, B3, C1, C2, C3] }})"),
                        None => format!("the glasses are {list}; or give a number, {{ cauchy = [A, B] }} or {{ sellmeier = [B1, B2, B3, C1, C2, C3] }}"),
                    };
                    self.err(&node.span, format!("`ior` of {} names no glass \"{name}\"", f.what), Some(help));
                    return (default, None);
                }
            },
            Value::Table(_) => {
                let what = format!("`ior` of {}", f.what);
                let Some(t) = self.table(node, &what, &["cauchy", "sellmeier"], &[]) else { return (default, None) };
                let d = match (t.get("cauchy"), t.get("sellmeier")) {
                    (Some(n), None) => self.numbers(n, "cauchy", &t, 2, "[A, B] (n = A + B/λ², λ in µm)", "[1.5046, 0.0042]").map(|v| Dispersion::Cauchy { a: v[0], b: v[1] }),
                    (None, Some(n)) => self
                        .numbers(n, "sellmeier", &t, 6, "[B1, B2, B3, C1, C2, C3] (C in µm²)", "[1.0396, 0.2318, 1.0105, 0.0060, 0.0200, 103.56]")
                        .map(|v| Dispersion::Sellmeier { b: [v[0], v[1], v[2]], c: [v[3], v[4], v[5]] }),
                    _ => {
                        self.err(&node.span, format!("{what} must have one of `cauchy` and `sellmeier`"), Some("for example ior = { cauchy = [1.5046, 0.0042] }".into()));
                        None
                    }
                };
                let Some(d) = d else { return (default, None) };
                // A resonance (λ² = Cᵢ) inside the visible range makes the index jump through infinity.
                if let Dispersion::Sellmeier { c, .. } = d {
                    if let Some(ci) = c.iter().find(|&&ci| (0.36 * 0.36..=0.83 * 0.83).contains(&ci)) {
                        self.err(&node.span, format!("{what} has a resonance at {:.0} nm (C = {ci} µm²), inside 360–830 nm: no index of refraction there", ci.sqrt() * 1000.0), Some("Sellmeier's C are squared wavelengths in µm² of resonances outside the visible range, e.g. 0.006 and 103.6 for BK7".into()));
                        return (default, None);
                    }
                }
                // The index must be a real number above 0 over all of 360–830 nm.
                let bad = (360..=830).map(f64::from).find(|&l| !(d.ior(l) > 0.0 && d.ior(l).is_finite()));
                if let Some(l) = bad {
                    self.err(&node.span, format!("{what} gives no index of refraction > 0 at {l} nm"), Some("check the coefficients' units: λ is in µm, Sellmeier's C in µm²".into()));
                    return (default, None);
                }
                d
            }
            _ => {
                self.type_error(node, "ior", f, "a number, a glass's name, { cauchy = [A, B] } or { sellmeier = [...] }", "1.5");
                return (default, None);
            }
        };
        (dispersion.n_d(), Some(dispersion))
    }

    /// A light's `temperature` or `spectrum` (not both, nor with `color`).
    pub(super) fn light_spectrum(&mut self, f: &Fields<'_>, kind: &str) -> Option<Spectrum> {
        let (t, s) = (f.get("temperature"), f.get("spectrum"));
        let node = t.or(s)?;
        if kind == "environment" {
            self.err(&node.span, format!("{} takes its colours from its map", f.what), Some("give `color` to tint it".into()));
            return None;
        }
        let given: Vec<&str> = ["color", "temperature", "spectrum"].into_iter().filter(|k| f.get(k).is_some()).collect();
        if given.len() > 1 {
            self.err(&node.span, format!("{} has {}: a light's colour is given once", f.what, given.join(" and ")), Some("keep one of `color`, `temperature` and `spectrum`".into()));
            return None;
        }
        let shape = if t.is_some() {
            Distribution::Blackbody(self.number_where(f, "temperature", |k| (100.0..=1e6).contains(&k), "a temperature in kelvin from 100 to 1000000 (a candle ≈ 1850, daylight ≈ 6500)")?)
        } else {
            match &node.value {
                Value::Str(name) => match Distribution::named(name) {
                    Some(s) => s,
                    None => {
                        let list = Distribution::NAMES.map(|n| format!("\"{n}\"")).join(", ");
                        self.err(&node.span, format!("`spectrum` of {} names no spectrum \"{name}\"", f.what), Some(format!("use one of {list}, or a table [[λ nm, value], …]")));
                        return None;
                    }
                },
                Value::Array(items) => {
                    let mut table = Vec::with_capacity(items.len());
                    for item in items {
                        let v = self.numbers(item, "spectrum", f, 2, "a list of [λ nm, value] pairs", "[[400, 0.5], [700, 1.0]]")?;
                        table.push((v[0], v[1]));
                    }
                    if table.len() < 2 || table.windows(2).any(|w| w[1].0 <= w[0].0) || table.iter().any(|&(l, v)| l <= 0.0 || v < 0.0) {
                        self.err(&node.span, format!("`spectrum` of {} must list two or more [λ, value] pairs, λ > 0 increasing, values ≥ 0", f.what), Some("for example spectrum = [[400, 0.5], [700, 1.0]]".into()));
                        return None;
                    }
                    Distribution::Tabulated(table)
                }
                _ => {
                    self.type_error(node, "spectrum", f, "a spectrum's name or a table [[λ nm, value], …]", "\"D65\"");
                    return None;
                }
            }
        };
        let spectrum = Spectrum::new(shape);
        if spectrum.is_none() {
            self.err(&node.span, format!("{}: the spectrum gives no visible light (360–830 nm)", f.what), Some("give values inside 360–830 nm".into()));
        }
        spectrum
    }
}
