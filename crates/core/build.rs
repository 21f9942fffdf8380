//! The build's identity: an FNV-1a digest of the core's own sources (`src/`), which results
//! files name in their `# build:` line (`provenance::CORE_SOURCE`), so that shards computed by
//! two different builds are not merged as one. The same sources give the same digest on every
//! machine and target (native and wasm), with or without git.

include!("build/source_digest.rs");

fn main() {
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=build/source_digest.rs");
    // The directory cargo runs this script for, read when it runs: `env!` would bake in where
    // the script was compiled, and a target directory shared by two checkouts reuses it (then
    // reading a checkout that may be gone: the digest of no files).
    let root = std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let root = Path::new(&root);
    assert!(
        root.join("src").is_dir(),
        "{}: no src/ to digest",
        root.display()
    );
    let h = source_digest(root);
    println!("cargo:rustc-env=ROTORPATH_CORE_SOURCE={h:016x}");
}
