//! Meshes, through the binary: wheel collisions given as meshes (their cylinder from the mesh's
//! extent about the axle), visuals drawn in the recording (STL, COLLADA, package meshes; an
//! undrawable one named with what is drawn instead), and broken or hostile mesh files (a
//! truncated STL, a NaN or zero scale, a parser's panic, a package mesh linking out of its
//! package, a COLLADA up axis that contradicts its link's other mesh) named by file.

use std::path::{Path, PathBuf};

use crate::common::*;
use crate::supports::{
    assert_input_error, cosim_clean, inspect_ok, run_ok, scenario, static_load_errors_pct, summary,
};
use crate::urdf_refusals::{inspect, ok, variant};

#[test]
fn a_mesh_wheel_collision_gives_its_cylinder_from_the_mesh_extent_about_the_axle() {
    let (out, _) = inspect_ok(&gallery("mesh_wheels.urdf"));
    // tyre.stl: a 72-segment cylinder r = 0.06 m, width 0.04 m (f32 vertices).
    assert!(
        out.contains("wheel radius r              0.0600 m"),
        "{out}"
    );
    for side in ["l", "r"] {
        assert!(
            out.contains(&format!(
                "substitution: wheel '{side}_wheel_link': its collision mesh "
            )),
            "{out}"
        );
    }
    assert!(
        out.contains("is taken as a cylinder r = 0.0600 m (the largest distance of a vertex from the joint axis), width 0.0400 m"),
        "{out}"
    );
    for (line, pct) in static_load_errors_pct(&out) {
        assert!(pct.abs() <= 0.5, "{line}");
    }
    assert!(
        out.contains("wheel radius                0.0600 m"),
        "{out}"
    );
    let dir = scratch("robot_physics_mesh_wheels");
    let f = scenario(&dir, "mesh_wheels", &gallery("mesh_wheels.urdf"), 0.001);
    run_ok(&f, &dir.join("out"));
    let s = summary(&dir.join("out"));
    assert_close(
        s["robot"]["params"]["wheel_radius_m"].as_f64().unwrap(),
        0.06,
        1e-6,
        "wheel radius from the mesh",
    );
    let report = std::fs::read_to_string(dir.join("out/report.md")).unwrap();
    assert!(
        report.contains("is taken as a cylinder r = 0.0600 m"),
        "{report}"
    );
}

/// A copy of `stl_visual.urdf` with its meshes in `dir`, the caster's collision line edited by
/// `edit`, and the caster mesh replaced by `caster_stl` when given.
fn stl_visual_copy(
    dir: &Path,
    edit: impl Fn(&str) -> String,
    caster_stl: Option<&[u8]>,
) -> PathBuf {
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    for m in ["deck.stl", "caster_cone.stl"] {
        std::fs::copy(gallery("meshes").join(m), dir.join("meshes").join(m)).unwrap();
    }
    if let Some(bytes) = caster_stl {
        std::fs::write(dir.join("meshes/caster_cone.stl"), bytes).unwrap();
    }
    let f = dir.join("robot.urdf");
    let text = std::fs::read_to_string(gallery("stl_visual.urdf")).unwrap();
    std::fs::write(&f, edit(&text)).unwrap();
    f
}

#[test]
fn a_truncated_stl_or_a_nan_mesh_scale_says_which_file_and_what_is_wrong() {
    // A binary STL cut short: detection leaves the caster out and the refusal says why.
    let tyre = std::fs::read(gallery("meshes/tyre.stl")).unwrap();
    let dir = scratch("robot_physics_truncated_stl");
    let f = stl_visual_copy(&dir, |t| t.to_string(), Some(&tyre[..1000]));
    let o = cosim_clean(&["inspect", f.to_str().unwrap()]);
    assert_input_error(
        &o,
        &[
            "robot.urdf",
            "no caster",
            "caster_cone.stl: a binary STL whose header counts 288 triangles is 84 + 50 x 288 = 14484 bytes, this file has 1000 (truncated?)",
        ],
    );
    // Named, the same file is the caster's error.
    let o = cosim_clean(&[
        "inspect",
        f.to_str().unwrap(),
        "--caster-joint",
        "caster_joint",
    ]);
    assert_input_error(&o, &["link 'caster_link'.collision.mesh", "truncated?"]);
    // A NaN scale on the caster's collision mesh.
    let dir = scratch("robot_physics_nan_scale");
    let f = stl_visual_copy(
        &dir,
        |t| {
            let visual = "<geometry><mesh filename=\"meshes/caster_cone.stl\"/></geometry>\n    </collision>";
            assert!(t.contains(visual), "the gallery file changed");
            t.replace(
                visual,
                "<geometry><mesh filename=\"meshes/caster_cone.stl\" scale=\"NaN 1 1\"/></geometry>\n    </collision>",
            )
        },
        None,
    );
    let o = cosim_clean(&["inspect", f.to_str().unwrap()]);
    assert_input_error(
        &o,
        &[
            "no caster",
            "link 'caster_link'.collision[0].geometry.mesh.scale",
            "got [NaN, 1.0, 1.0]",
        ],
    );
}

#[test]
fn collada_visuals_are_drawn_and_an_undrawable_one_is_said_so_truthfully() {
    let (out, err) = inspect_ok(&gallery("dae_visuals.urdf"));
    assert!(!out.contains("warning"), "{out}");
    assert!(!err.contains("warning"), "{err}");
    let dir = scratch("robot_physics_dae");
    let f = scenario(&dir, "dae_visuals", &gallery("dae_visuals.urdf"), 0.001);
    let err = run_ok(&f, &dir.join("out"));
    assert!(!err.contains("warning"), "{err}");
    assert_eq!(
        dir.join("out/recording.rrd").is_file(),
        cfg!(feature = "record")
    );
    // Broken COLLADA files: the body (a cylinder collision) is drawn as its collision; the bumper
    // (COLLADA visual and collision) is not drawn at all, and the warning says so.
    let copy = dir.join("broken");
    std::fs::create_dir_all(copy.join("meshes")).unwrap();
    std::fs::write(copy.join("meshes/body.dae"), "<COLLADA>cut").unwrap();
    std::fs::write(copy.join("meshes/bumper.dae"), "not xml").unwrap();
    let urdf = copy.join("dae_visuals.urdf");
    std::fs::copy(gallery("dae_visuals.urdf"), &urdf).unwrap();
    let (_, err) = inspect_ok(&urdf);
    let warning = err
        .lines()
        .find(|l| l.contains("mesh visual(s) not found or not drawable"))
        .unwrap_or_else(|| panic!("no warning: {err}"));
    assert!(warning.contains("2 mesh visual(s)"), "{warning}");
    assert!(
        warning.contains("link 'base_link': ")
            && warning.contains("body.dae: not a readable COLLADA file"),
        "{warning}"
    );
    assert!(
        warning.contains("drawn as its 1 collision shape(s) instead"),
        "{warning}"
    );
    assert!(
        warning.contains("link 'bumper': ")
            && warning.contains("not drawn: its collision cannot be drawn either"),
        "{warning}"
    );
}

#[test]
fn resolved_meshes_are_drawn_in_the_recording_and_missing_ones_are_not_fatal() {
    let dir = scratch("robots_recording");
    let scenario = |package_path: &str| {
        format!(
            "name = \"stl\"\n[robot]\nurdf = {:?}\n{package_path}\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [0.3, 0.0], [0.6, 0.0], [0.9, 0.0]]\ncruise_speed_mps = 0.2\naccel_limit_mps2 = 0.3\n",
            gallery("stl_visual.urdf").to_str().unwrap()
        )
    };
    let urdf_dir = root().join("urdf");
    let urdf_dir = urdf_dir.to_str().unwrap();
    let in_scenario = format!("package_path = [{urdf_dir:?}]");
    // The package root in `[robot]`, on the command line, or nowhere.
    for (name, package_path, option, deck_drawn) in [
        ("found", in_scenario.as_str(), None, true),
        ("option", "", Some(urdf_dir), true),
        ("missing", "", None, false),
    ] {
        let f = dir.join(format!("{name}.toml"));
        std::fs::write(&f, scenario(package_path)).unwrap();
        let out = dir.join(name);
        let mut args = vec!["run", f.to_str().unwrap(), "--out", out.to_str().unwrap()];
        if let Some(p) = option {
            args.extend(["--package-path", p]);
        }
        let o = cosim_env(&args, None);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        assert_eq!(
            stderr(&o).matches("warning:").count(),
            usize::from(!deck_drawn),
            "{}",
            stderr(&o)
        );
        if cfg!(feature = "record") {
            let rrd = std::fs::read(out.join("recording.rrd")).unwrap();
            let has = |needle: &str| rrd.windows(needle.len()).any(|w| w == needle.as_bytes());
            // The STL bytes are in the recording (its header survives the compression).
            assert_eq!(has("solid deck"), deck_drawn, "{name}: the deck's STL");
        }
    }
    // A collision mesh that does not resolve: detection skips it with a warning (here leaving no
    // caster, an input error); named, the caster's mesh is an input error naming the element.
    let copy = dir.join("moved.urdf");
    std::fs::copy(gallery("stl_visual.urdf"), &copy).unwrap();
    let copy = copy.to_str().unwrap();
    let o = cosim_env(&["inspect", copy], None);
    assert_input_error_naming(&o, "moved.urdf", "robot (caster joints)");
    assert!(stderr(&o).contains("caster_cone.stl"), "{}", stderr(&o));
    let o = cosim_env(&["inspect", copy, "--caster-joint", "caster_joint"], None);
    assert_input_error_naming(&o, "moved.urdf", "link 'caster_link'.collision.mesh");
}

/// Issue 36 item 3: a COLLADA `<p>` index past its source (999999999) made mesh-loader panic.
/// Every mesh parser runs guarded: the panic becomes the file's error. As a visual (and the
/// bumper's collision) it is a warning naming the file and the parser's failure, exit 0; as a
/// wheel's collision it is exit 2 naming the field and the file; never a panic.
#[test]
fn a_mesh_parsers_panic_is_the_files_error() {
    let dir = scratch("reliability_dae_index");
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    let gallery_dir = root().join("urdf/gallery");
    let urdf = std::fs::read_to_string(gallery_dir.join("dae_visuals.urdf")).unwrap();
    std::fs::copy(
        gallery_dir.join("meshes/body.dae"),
        dir.join("meshes/body.dae"),
    )
    .unwrap();
    let bumper = std::fs::read_to_string(gallery_dir.join("meshes/bumper.dae")).unwrap();
    assert!(bumper.contains("<p>2 6 7"), "the gallery bumper changed");
    std::fs::write(
        dir.join("meshes/bumper.dae"),
        bumper.replacen("<p>2 6 7", "<p>999999999 6 7", 1),
    )
    .unwrap();
    std::fs::write(dir.join("visual.urdf"), &urdf).unwrap();
    let o = cosim(&["inspect", "visual.urdf"], &dir);
    let text = format!("{}{}", stdout(&o), stderr(&o));
    assert_eq!(o.status.code(), Some(0), "{text}");
    assert!(
        text.contains("bumper.dae: not a readable COLLADA file: the COLLADA parser failed on")
            && !text.contains("panicked"),
        "{text}"
    );
    let start = urdf.find("<link name=\"left_wheel\">").unwrap();
    let end = start + urdf[start..].find("</link>").unwrap();
    let wheel = urdf[start..end].replace(
        "<collision>\n      <origin rpy=\"1.5707963267948966 0 0\"/>\n      <geometry><cylinder radius=\"0.036\" length=\"0.02\"/></geometry>\n    </collision>",
        "<collision>\n      <geometry><mesh filename=\"meshes/bumper.dae\"/></geometry>\n    </collision>",
    );
    assert!(wheel.contains("bumper.dae"), "the gallery wheel changed");
    std::fs::write(
        dir.join("wheel.urdf"),
        format!("{}{}{}", &urdf[..start], wheel, &urdf[end..]),
    )
    .unwrap();
    let o = cosim(&["inspect", "wheel.urdf"], &dir);
    refused(
        &o,
        &[
            "'left_wheel'.collision[0].geometry.mesh",
            "bumper.dae",
            "the COLLADA parser failed",
        ],
    );
}

/// Issue 36 item 4: a `package://` visual that is a link to a file outside its package was read
/// and its bytes copied into the recording. A package-relative path must stay inside its
/// package once links are resolved: the visual is not opened, and the warning says why.
#[test]
fn a_package_mesh_that_links_out_of_its_package_is_not_read() {
    let dir = scratch("rel_package_link");
    let meshes = dir.join("pkgs/gallery_description/meshes");
    std::fs::create_dir_all(&meshes).unwrap();
    std::fs::create_dir_all(dir.join("secret")).unwrap();
    std::fs::copy(
        root().join("urdf/gallery/meshes/deck.stl"),
        dir.join("secret/base.stl"),
    )
    .unwrap();
    std::os::unix::fs::symlink(dir.join("secret/base.stl"), meshes.join("base.stl")).unwrap();
    // A link that stays inside the package is read as before.
    std::fs::copy(
        root().join("urdf/gallery/meshes/deck.stl"),
        meshes.join("lds_real.stl"),
    )
    .unwrap();
    std::os::unix::fs::symlink(meshes.join("lds_real.stl"), meshes.join("lds.stl")).unwrap();
    let urdf = root().join("urdf/gallery/ros_box_caster.urdf");
    let o = cosim(
        &["inspect", s(&urdf), "--package-path", s(&dir.join("pkgs"))],
        &dir,
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains("'package://gallery_description/meshes/base.stl'")
            && err.contains("is a link to a file outside its package"),
        "{err}"
    );
    assert!(
        !err.contains("meshes/lds.stl"),
        "the link inside the package is read: {err}"
    );
}

/// `urdf/gallery/stl_visual.urdf` copied into `dir` with its caster's mesh, the deck's visual
/// mesh `deck_mesh` (a path relative to `dir`) with the attributes `attrs` after its filename.
fn deck_visual_robot(dir: &Path, deck_mesh: &str, attrs: &str) -> std::path::PathBuf {
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    std::fs::copy(
        gallery("meshes/caster_cone.stl"),
        dir.join("meshes/caster_cone.stl"),
    )
    .unwrap();
    let text = std::fs::read_to_string(gallery("stl_visual.urdf")).unwrap();
    let deck = "<mesh filename=\"package://gallery/meshes/deck.stl\"/>";
    assert!(text.contains(deck), "the gallery deck changed");
    write(
        dir,
        "robot.urdf",
        &text.replace(deck, &format!("<mesh filename=\"{deck_mesh}\"{attrs}/>")),
    )
}

/// Issue 36 items 16 and 4 (second part): an undrawable visual (a truncated or garbage STL, a
/// garbage OBJ, glTF or GLB) gave exit 0 and no word, and its bytes went into the recording as
/// they were. Each is named in a warning with what was drawn instead (the link's collision
/// box), and a file that does not parse is not logged: its bytes are not in `recording.rrd`.
#[test]
fn an_undrawable_visual_is_named_with_what_is_drawn_instead() {
    let dir = scratch("rel_undrawable");
    let secret = "SECRET-36-not-a-mesh ";
    let garbage = secret.repeat(8);
    let mut truncated_stl = format!("{secret:<80}").into_bytes();
    truncated_stl.extend(12u32.to_le_bytes());
    truncated_stl.extend([0u8; 150]);
    let mut garbage_glb = b"glTF".to_vec();
    garbage_glb.extend(2u32.to_le_bytes());
    garbage_glb.extend(((12 + garbage.len()) as u32).to_le_bytes());
    garbage_glb.extend(garbage.as_bytes());
    for (name, bytes) in [
        ("cut.stl", truncated_stl),
        ("garbage.stl", garbage.clone().into_bytes()),
        ("garbage.obj", garbage.clone().into_bytes()),
        ("garbage.gltf", garbage.clone().into_bytes()),
        ("garbage.glb", garbage_glb),
    ] {
        let case = dir.join(name.replace('.', "_"));
        let u = deck_visual_robot(&case, &format!("meshes/{name}"), "");
        std::fs::write(case.join("meshes").join(name), bytes).unwrap();
        let o = cosim(&["inspect", s(&u)], &case);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(0), "{name}: {err}");
        assert!(
            err.contains(&format!("meshes/{name}"))
                && err.contains("link 'base_link'")
                && err.contains("drawn as its 1 collision shape(s) instead"),
            "{name}: {err}"
        );
        if cfg!(feature = "record") && name == "garbage.stl" {
            let f = write(&case, "t.toml", &tiny_text("").replace(s(&urdf()), s(&u)));
            let o = cosim(&["run", s(&f), "--out", "out"], &case);
            assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
            let rrd = std::fs::read(case.join("out/recording.rrd")).unwrap();
            let has = |n: &str| rrd.windows(n.len()).any(|w| w == n.as_bytes());
            assert!(!has(secret.trim()), "the garbage file is in the recording");
        }
    }
    // A drawable OBJ, glTF (its buffer inside it) and GLB are drawn without a word.
    let json = r#"{"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"buffers":[{"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAA","byteLength":12}]}"#;
    let mut glb_json = json
        .replace(
            r#""uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAA","#,
            "",
        )
        .into_bytes();
    while !glb_json.len().is_multiple_of(4) {
        glb_json.push(b' ');
    }
    let mut glb = b"glTF".to_vec();
    glb.extend(2u32.to_le_bytes());
    glb.extend(((12 + 8 + glb_json.len() + 8 + 12) as u32).to_le_bytes());
    glb.extend((glb_json.len() as u32).to_le_bytes());
    glb.extend(0x4E4F_534Au32.to_le_bytes());
    glb.extend(&glb_json);
    glb.extend(12u32.to_le_bytes());
    glb.extend(0x004E_4942u32.to_le_bytes());
    glb.extend([0u8; 12]);
    for (name, bytes) in [
        (
            "good.obj",
            b"v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nf 1 2 3\n".to_vec(),
        ),
        ("good.gltf", json.as_bytes().to_vec()),
        ("good.glb", glb),
    ] {
        let case = dir.join(name.replace('.', "_"));
        let u = deck_visual_robot(&case, &format!("meshes/{name}"), "");
        std::fs::write(case.join("meshes").join(name), bytes).unwrap();
        let o = cosim(&["inspect", s(&u)], &case);
        assert!(!stderr(&o).contains("warning"), "{name}: {}", stderr(&o));
    }
}

/// Issue 36 item 10 (the visual part): a visual mesh scale of NaN or 0 was accepted without a
/// word. The docs say a scale must be finite and non-zero: the visual is named in a warning
/// with its scale, and drawn as its link's collision instead.
#[test]
fn a_visual_mesh_scale_of_nan_or_zero_is_named() {
    let dir = scratch("rel_visual_scale");
    for (k, scale) in ["nan nan nan", "1 0 1"].iter().enumerate() {
        let case = dir.join(format!("s{k}"));
        let u = deck_visual_robot(&case, "meshes/deck.stl", &format!(" scale=\"{scale}\""));
        std::fs::copy(gallery("meshes/deck.stl"), case.join("meshes/deck.stl")).unwrap();
        let o = cosim(&["inspect", s(&u)], &case);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(0), "{err}");
        assert!(
            err.contains("'meshes/deck.stl': its mesh.scale must be finite and non-zero")
                && err.contains("drawn as its 1 collision shape(s) instead"),
            "{scale}: {err}"
        );
    }
}

#[test]
fn a_dae_whose_declared_up_axis_contradicts_its_links_other_mesh_is_read_as_written_and_reported() {
    // Each cover's collision DAE declares Y_UP while its vertices, as written, are its STL
    // visual's: read with the declared axis it would reach 44 mm below the ground plane.
    let o = inspect(&gallery("dae_up_axis.urdf"));
    let out = ok(&o);
    for cover in ["front_cover_link", "rear_cover_link"] {
        let needle = format!(
            "warning: link '{cover}': collision mesh {} declares Y_UP, but its vertices as written match the link's other mesh {} (bounding boxes 0.00 mm apart; turned by the declared axis, 90.00 mm apart): read as written, lowest point z = 0.0460 m in the root frame (declared reading: -0.0440 m). Rule: a COLLADA file whose declared up axis turns it away from its link's other mesh while its vertices as written match that mesh is read as written",
            s(&gallery("meshes/cover_y_up.dae")),
            s(&gallery("meshes/cover.stl"))
        );
        assert!(out.contains(&needle), "{needle:?} not in {out}");
    }
    // Without the STL to compare with, the declared axis holds (as assimp and RViz read it), and
    // the cover reaches below the ground: both covers in one message.
    let dir = scratch("sources_dae_up");
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    std::fs::copy(
        gallery("meshes/cover_y_up.dae"),
        dir.join("meshes/cover_y_up.dae"),
    )
    .unwrap();
    let f = variant(
        &dir,
        "dae_up_axis.urdf",
        "no_visual.urdf",
        &[
            (
                "<visual><geometry><mesh filename=\"meshes/cover.stl\"/></geometry></visual>",
                "",
            ),
            (
                "<visual><geometry><mesh filename=\"meshes/cover.stl\"/></geometry></visual>",
                "",
            ),
        ],
    );
    refused(
        &inspect(&f),
        &[
            "no_visual.urdf",
            "2 problems",
            "link 'front_cover_link'.collision: reaches 44.00 mm below the wheels' ground plane",
            "link 'rear_cover_link'.collision: reaches 44.00 mm below the wheels' ground plane",
        ],
    );
}
