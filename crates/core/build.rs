//! The build's identity: an FNV-1a digest of the core's own sources (`src/`), which results
//! files name in their `# build:` line (`provenance::CORE_SOURCE`), so that shards computed by
//! two different builds are not merged as one. The same sources give the same digest on every
//! machine and target (native and wasm), with or without git.

include!("build/source_digest.rs");

fn main() {
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=build/source_digest.rs");
    let h = source_digest(Path::new(env!("CARGO_MANIFEST_DIR")));
    println!("cargo:rustc-env=ROTORPATH_CORE_SOURCE={h:016x}");
}
