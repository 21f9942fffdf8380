//! The wgpu 3D view: camera, CPU geometry, what each frame sends, GPU pipelines.

pub mod camera;
pub mod ensemble;
pub mod fill;
pub mod frame;
pub mod gpu;
pub mod mesh;
pub mod scene;
pub mod uniforms;
