//! The one light interface (`LightSource`: `sample_li`, `pdf_li`, `le`)
//! over every light kind: the list a path samples, each sample's density
//! against `pdf_li`, the densities' normalisation, and the radiance each
//! kind gives; and the choice of which lights a vertex samples
//! (`[render] light_sampler`).

mod common;

use luxel::color::Color;
use luxel::lights::{LightContext, LightSource, Source};
use luxel::math::{Ray, Vec3};
use luxel::sampling::Rng;
use luxel::spectrum::Rgb;

fn numbers(rng: &mut Rng) -> [f64; 4] {
    [rng.next_f64(), rng.next_f64(), rng.next_f64(), rng.next_f64()]
}

#[test]
fn every_light_is_one_source_in_the_order_paths_sample_them() {
    let scene = common::every_light_and_bsdf("order");
    let sources: Vec<(Source, usize)> = scene.light_sources().map(|(s, l)| (s, l.dimensions())).collect();
    // Lights in file order but the ambient one (#3, part of the uniform
    // environment), the uniform environment, then the lamp sphere (#7)
    // and the lamp quad (#8).
    let want = [(Source::Light(0), 0), (Source::Light(1), 0), (Source::Light(2), 0), (Source::Light(4), 4), (Source::Environment, 2), (Source::Emitter(7), 3), (Source::Emitter(8), 3)];
    assert_eq!(sources, want);
    // Each by its place in the list, as a vertex that picks one finds it.
    assert_eq!(scene.light_count(), want.len());
    for (k, w) in want.iter().enumerate() {
        assert_eq!(scene.light_source(k).map(|(s, l)| (s, l.dimensions())), Some(*w), "light {k}");
    }
    assert!(scene.light_source(want.len()).is_none());
    let infinite: Vec<Source> = scene.infinite_lights().map(|(s, _)| s).collect();
    assert_eq!(infinite, [Source::Light(4), Source::Environment]);
    assert!(scene.area_light(7).is_some() && scene.area_light(8).is_some() && scene.area_light(0).is_none());
    // A black environment is no light.
    let dark = common::scene("[render]\nbackground = [0, 0, 0]\n[[objects]]\ntype = \"plane\"\n[[lights]]\ntype = \"point\"\nposition = [0, 1, 0]\nshadows = false\n");
    assert_eq!(dark.light_sources().map(|(s, _)| s).collect::<Vec<_>>(), [Source::Light(0)]);
    let ctx = LightContext { p: Vec3::ZERO, n: Vec3::Y, time: 0.0 };
    let (_, point) = dark.light_sources().next().unwrap();
    let s = point.sample_li(&ctx, &[0.0; 4], &Rgb).unwrap();
    assert!(!s.shadows && s.delta && s.pdf == 1.0 && (s.distance - 1.0).abs() < 1e-12 && (s.wi - Vec3::Y).length() < 1e-12);
}

/// The density a light's sample reports is its `pdf_li` at the sampled
/// direction (for an area light, at the point a ray along it meets).
#[test]
fn a_samples_density_is_the_lights_pdf_li() {
    let scene = common::every_light_and_bsdf("density");
    let mut rng = Rng::for_sample(7, 0, 0, 0);
    let mut checked = [0usize; 3];
    for i in 0..400 {
        let p = Vec3::new(-3.0 + 6.0 * rng.next_f64(), 0.0, -2.0 + 4.0 * rng.next_f64());
        let ctx = LightContext { p, n: Vec3::Y, time: 0.0 };
        for (source, light) in scene.light_sources() {
            let Some(s) = light.sample_li(&ctx, &numbers(&mut rng), &Rgb) else { continue };
            assert!((s.wi.length() - 1.0).abs() < 1e-9, "{source:?}: wi not unit");
            match light {
                LightSource::Delta(_) => {
                    assert!(s.delta && s.pdf == 1.0);
                    assert_eq!(light.pdf_li(&ctx, s.wi, p, Vec3::Y), 0.0);
                }
                LightSource::Map(..) | LightSource::Uniform { .. } => {
                    assert!(!s.delta && s.distance.is_infinite());
                    let pdf = light.pdf_li(&ctx, s.wi, Vec3::ZERO, Vec3::ZERO);
                    assert!((pdf - s.pdf).abs() <= 1e-9 * s.pdf, "{source:?} sample {i}: pdf {} against pdf_li {pdf}", s.pdf);
                    assert_eq!(s.li, light.le(s.wi, &Rgb), "{source:?}: the radiance arriving is what an escaping ray sees");
                    checked[0] += 1;
                }
                LightSource::Area { light: area, .. } => {
                    assert!(!s.delta && s.distance > 0.0);
                    let Some(hit) = scene.intersect(&Ray::new(p + Vec3::Y * 1e-6, s.wi), 0.0, f64::INFINITY) else { continue };
                    if hit.object != area.object {
                        continue; // another object lies in between
                    }
                    // (Loose: near a sphere's silhouette the distance is ill-conditioned.)
                    assert!(((hit.point - p).length() - s.distance).abs() < 1e-4 * s.distance, "{source:?}: distance {} against {}", (hit.point - p).length(), s.distance);
                    let pdf = light.pdf_li(&ctx, s.wi, hit.point, hit.normal);
                    assert!((pdf - s.pdf).abs() <= 1e-5 * s.pdf, "{source:?} sample {i}: pdf {} against pdf_li {pdf}", s.pdf);
                    checked[if area.object == 7 { 1 } else { 2 }] += 1;
                }
            }
        }
    }
    assert!(checked.iter().all(|&n| n > 50), "too few samples checked: {checked:?}");
}

/// Each sampling density integrates to 1 over the directions it covers:
/// `E[pdf_li(ω) · 4π]` over uniform directions ω. The sphere lamp's is a
/// cone: `pdf_li` is constant over it, so it integrates to its solid angle
/// times the constant.
#[test]
fn each_sampling_density_integrates_to_one() {
    let scene = common::every_light_and_bsdf("normalised");
    let ctx = LightContext { p: Vec3::new(0.3, 0.0, 0.7), n: Vec3::Y, time: 0.0 };
    let mut rng = Rng::for_sample(11, 0, 0, 0);
    let n = 400_000;
    for (source, light) in scene.infinite_lights() {
        let mut sum = 0.0;
        for _ in 0..n {
            let z = 1.0 - 2.0 * rng.next_f64();
            let phi = std::f64::consts::TAU * rng.next_f64();
            let r = (1.0 - z * z).max(0.0).sqrt();
            let w = Vec3::new(r * phi.cos(), r * phi.sin(), z);
            sum += light.pdf_li(&ctx, w, Vec3::ZERO, Vec3::ZERO) * 4.0 * std::f64::consts::PI;
        }
        let integral = sum / f64::from(n);
        assert!((integral - 1.0).abs() < 0.02, "{source:?}: ∫ pdf_li dω = {integral}");
    }
}

/// What each kind gives: a delta light its `incident` light, the uniform
/// environment the scene's `environment()`, lights that are not at
/// infinity nothing to an escaping ray.
#[test]
fn each_kind_gives_the_radiance_of_its_definition() {
    let scene = common::every_light_and_bsdf("radiance");
    let p = Vec3::new(0.2, 0.0, 0.4);
    let ctx = LightContext { p, n: Vec3::Y, time: 0.0 };
    let d = Vec3::new(0.3, 0.8, -0.2).normalize();
    for (source, light) in scene.light_sources() {
        match (source, light) {
            (Source::Light(i), LightSource::Delta(l)) => {
                let inc = scene.lights[i].incident(p).unwrap();
                let s = light.sample_li(&ctx, &[0.5; 4], &Rgb).unwrap();
                assert!((s.li - inc.intensity).max_element().abs() < 1e-12 && s.wi == inc.l && s.distance == inc.distance && s.shadows == l.shadows);
                assert_eq!(light.le(d, &Rgb), Color::ZERO);
            }
            (Source::Environment, LightSource::Uniform { .. }) => assert_eq!(light.le(d, &Rgb), scene.environment()),
            (Source::Light(_), LightSource::Map(l, map)) => assert_eq!(light.le(d, &Rgb), l.strength() * map.radiance(d)),
            (Source::Emitter(o), LightSource::Area { emission, .. }) => {
                assert_eq!(emission, scene.materials[scene.objects[o].material].emission);
                assert_eq!(light.le(d, &Rgb), Color::ZERO);
            }
            other => panic!("a source told by the wrong id: {other:?}"),
        }
    }
}

/// A light's share of an image: its mean and the mean's standard error, per channel.
#[derive(Debug)]
struct Share {
    source: Source,
    mean: [f64; 3],
    error: [f64; 3],
}

/// Each light's share of the every-light scene's image traced under
/// `sampler` at `spp` samples a pixel: by [`Source`], the mean over the
/// pixels' samples of what the light gave a sample, with the standard
/// error of that mean (per channel); and how many shadow rays it took.
fn shares_by_source(sampler: luxel::lights::LightSampler, spp: u32) -> (Vec<Share>, u64) {
    use luxel::integrators::path::{trace, Tally};
    use luxel::integrators::RayCount;
    use luxel::sampling::{Sampler, SamplerKind};
    struct BySource(Vec<(Source, Color)>);
    impl Tally for BySource {
        fn add(&mut self, c: Color, source: Source, _: u32, _: Color) {
            match self.0.iter_mut().find(|(s, _)| *s == source) {
                Some((_, sum)) => *sum += c,
                None => self.0.push((source, c)),
            }
        }
    }
    let mut scene = common::every_light_and_bsdf(&format!("choice-{}", sampler.name()));
    scene.render.light_sampler = sampler;
    scene.render.width = 24;
    scene.render.height = 18;
    let (w, h) = (scene.render.width, scene.render.height);
    // Each source's sum and sum of squares over the samples.
    let mut moments: Vec<Share> = Vec::new();
    let mut rays = RayCount::default();
    for y in 0..h {
        for x in 0..w {
            for s in 0..spp {
                let mut rng = Sampler::new(SamplerKind::Sobol, 7, x, y, s);
                let (u, v) = (rng.next_f64(), rng.next_f64());
                let ray = scene.camera.ray(f64::from(x) + u, f64::from(y) + v, w, h);
                let mut sample = BySource(Vec::new());
                trace(&scene, &ray, &mut rays, &mut rng, &Rgb, &mut sample);
                for (source, c) in sample.0 {
                    let k = moments.iter().position(|m| m.source == source).unwrap_or_else(|| {
                        moments.push(Share { source, mean: [0.0; 3], error: [0.0; 3] });
                        moments.len() - 1
                    });
                    for (ch, v) in c.to_array().into_iter().enumerate() {
                        moments[k].mean[ch] += v;
                        moments[k].error[ch] += v * v;
                    }
                }
            }
        }
    }
    let n = f64::from(w * h * spp);
    // From the sums and sums of squares to the means and their errors.
    for m in &mut moments {
        for ch in 0..3 {
            let mean = m.mean[ch] / n;
            m.error[ch] = ((m.error[ch] / n - mean * mean).max(0.0) / (n - 1.0)).sqrt();
            m.mean[ch] = mean;
        }
    }
    (moments, rays.shadow)
}

#[test]
fn one_light_a_vertex_converges_to_what_every_light_a_vertex_gives() {
    use luxel::lights::LightSampler;
    // The same estimator either way: choosing one light uniformly divides
    // its share by the choice's probability and weighs MIS by the choice's
    // density, so each light's share of the image (emitters seen directly
    // or found by BSDF samples, every light's next-event estimation)
    // agrees, within five standard errors of the difference.
    let spp = 256;
    let (all, all_shadows) = shares_by_source(LightSampler::All, spp);
    let (one, one_shadows) = shares_by_source(LightSampler::Uniform, spp);
    let lights = common::every_light_and_bsdf("choice-count").light_count();
    assert!(lights >= 7, "{lights} lights");
    assert_eq!(all.len(), lights, "every light gives a share: {all:?}");
    for a in &all {
        let source = a.source;
        let b = one.iter().find(|b| b.source == source).unwrap_or_else(|| panic!("{source:?} gave no share with one light a vertex"));
        for c in 0..3 {
            let se = a.error[c].hypot(b.error[c]);
            assert!((a.mean[c] - b.mean[c]).abs() <= 5.0 * se + 1e-9, "{source:?}, channel {c}: every light {} ± {}, one light {} ± {}", a.mean[c], a.error[c], b.mean[c], b.error[c]);
            assert!(se <= 0.1 * a.mean[c], "{source:?}, channel {c}: the test is too noisy to tell (±{se} on {})", a.mean[c]);
        }
    }
    // One shadow ray a vertex instead of one a light.
    assert!((one_shadows as f64) < 0.3 * all_shadows as f64, "shadow rays: one light {one_shadows}, every light {all_shadows}");
}
