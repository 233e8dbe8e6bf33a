//! Tools to see each term of the lighting equation: a pixel's explanation,
//! component images, parameter sweeps and plots of BRDF lobes and light
//! curves.

pub mod canvas;
pub mod components;
pub mod contact_sheet;
pub mod explain;
pub mod plot_brdf;
pub mod plot_light;
pub mod plot_spectrum;
pub mod sweep;
pub mod text;
