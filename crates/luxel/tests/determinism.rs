//! The same scene, seed and spp give the same bits on 1 or 2 threads; the
//! seed changes the sample pattern and nothing else.

mod common;

#[test]
fn one_and_two_threads_give_identical_bits() {
    for filter in ["box", "tent"] {
        let mut scene = luxel::scene::default_scene();
        scene.render.width = 96;
        scene.render.height = 54;
        scene.render.spp = 5;
        scene.render.filter = if filter == "tent" { luxel::film::PixelFilter::Tent } else { luxel::film::PixelFilter::Box };
        let one = common::render_with(&scene, Some(1));
        let two = common::render_with(&scene, Some(2));
        let three = common::render_with(&scene, Some(3));
        assert!(one.pixels() == two.pixels() && two.pixels() == three.pixels(), "{filter}: thread count changed the image");
        scene.render.seed = 7;
        let reseeded = common::render_with(&scene, Some(2));
        assert!(reseeded.pixels() != one.pixels(), "{filter}: the seed must change the samples");
    }
}

#[test]
fn one_sample_goes_through_the_pixel_centre() {
    let mut scene = luxel::scene::default_scene();
    scene.render.spp = 1;
    for filter in [luxel::film::PixelFilter::Box, luxel::film::PixelFilter::Tent] {
        scene.render.filter = filter;
        assert_eq!(luxel::render::sample_position(&scene, 3, 7, 0), (3.5, 7.5));
    }
    scene.render.spp = 16;
    scene.render.filter = luxel::film::PixelFilter::Box;
    for s in 0..16 {
        let (x, y) = luxel::render::sample_position(&scene, 3, 7, s);
        assert!((3.0..4.0).contains(&x) && (7.0..8.0).contains(&y));
    }
}
