//! The build script's cache: a model whose file and generator are unchanged is not derived
//! again (its module in the output folder is kept), an edited one is.

use std::path::PathBuf;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("walker-cache-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn only_an_edited_model_is_generated_again() {
    let root = scratch("edit");
    let (models, out) = (root.join("models"), root.join("out"));
    std::fs::create_dir_all(&models).unwrap();
    let workspace = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models");
    for m in ["compass_gait", "rimless_wheel"] {
        let f = format!("{m}.toml");
        std::fs::copy(workspace.join(&f), models.join(&f)).unwrap();
    }
    walker_derive::generate_dir(&models, &out).unwrap();
    let module = |m: &str| std::fs::read_to_string(out.join(format!("{m}.rs"))).unwrap();
    let fresh = module("rimless_wheel");
    // Mark both generated modules: a module that is generated again loses its mark.
    for m in ["compass_gait", "rimless_wheel"] {
        let p = out.join(format!("{m}.rs"));
        std::fs::write(&p, module(m) + "// mark\n").unwrap();
    }
    // Unchanged files: nothing is generated again.
    walker_derive::generate_dir(&models, &out).unwrap();
    assert!(module("compass_gait").ends_with("// mark\n"));
    assert!(module("rimless_wheel").ends_with("// mark\n"));
    // Edit one model: that one alone is generated again (its content hash changes with it).
    let f = models.join("rimless_wheel.toml");
    let text = std::fs::read_to_string(&f).unwrap();
    std::fs::write(&f, text.clone() + "\n# an edit\n").unwrap();
    walker_derive::generate_dir(&models, &out).unwrap();
    let edited = module("rimless_wheel");
    assert!(!edited.ends_with("// mark\n"));
    assert_ne!(edited, fresh, "the edited file's hash is in the module");
    // Back to the first text: the module is the first run's again.
    std::fs::write(&f, text).unwrap();
    walker_derive::generate_dir(&models, &out).unwrap();
    assert!(
        module("rimless_wheel") == fresh,
        "the module of the original file"
    );
    assert!(module("compass_gait").ends_with("// mark\n"));
    // A deleted module is generated again even with a valid note.
    std::fs::remove_file(out.join("compass_gait.rs")).unwrap();
    walker_derive::generate_dir(&models, &out).unwrap();
    assert!(!module("compass_gait").ends_with("// mark\n"));
    let _ = std::fs::remove_dir_all(&root);
}
