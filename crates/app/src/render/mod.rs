//! The wgpu 3D view: camera, CPU geometry, GPU pipelines.

pub mod camera;
pub mod mesh;
pub mod scene;
pub mod uniforms;
