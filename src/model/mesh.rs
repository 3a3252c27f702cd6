//! Mesh files named by a URDF: where they are (`package://`, `file://`, relative paths), for
//! collision meshes their vertices (STL, binary or ASCII, OBJ and COLLADA), and the triangles of
//! COLLADA visuals. The only user of `mesh-loader` (COLLADA).

use std::path::{Path, PathBuf};

use nalgebra::Vector3;

/// The environment variable of ROS 1 package roots (colon-separated folders).
pub(super) const ROS_PACKAGE_PATH: &str = "ROS_PACKAGE_PATH";

/// The environment variable of ROS 2 install prefixes (colon-separated): each prefix's `share`
/// folder holds its packages.
pub(super) const AMENT_PREFIX_PATH: &str = "AMENT_PREFIX_PATH";

/// Where to look for packages (`package://` URIs, xacro's `$(find PKG)`): the given folders
/// first, then `ROS_PACKAGE_PATH`'s folders, then `AMENT_PREFIX_PATH`'s prefixes' `share`
/// folders.
pub(super) fn package_roots(given: &[PathBuf]) -> Vec<PathBuf> {
    let env = |name: &str| -> Vec<PathBuf> {
        let value = std::env::var_os(name).unwrap_or_default();
        std::env::split_paths(&value)
            .filter(|p| !p.as_os_str().is_empty())
            .collect()
    };
    let ament = env(AMENT_PREFIX_PATH).into_iter().map(|p| p.join("share"));
    given
        .iter()
        .cloned()
        .chain(env(ROS_PACKAGE_PATH))
        .chain(ament)
        .collect()
}

/// Whether a `package://` URI would leave its package's folder: a package name that is not a
/// plain name, or a path inside it with `..`, a root or a prefix. Such a URI never resolves.
pub(super) fn leaves_package(uri: &str) -> bool {
    use std::path::Component;
    let Some(rest) = uri.strip_prefix("package://") else {
        return false;
    };
    let Some((pkg, inner)) = rest.split_once('/') else {
        return false;
    };
    let plain = |p: &Path| p.components().all(|c| matches!(c, Component::Normal(_)));
    pkg.is_empty() || !plain(Path::new(pkg)) || !plain(Path::new(inner))
}

/// Whether `file` is still inside the folder `package` once every link on the way is resolved:
/// a `package://` mesh that is a link to a file outside its package (which would put any file
/// the process can read into a recording) does not resolve.
fn stays_inside(file: &Path, package: &Path) -> bool {
    match (file.canonicalize(), package.canonicalize()) {
        (Ok(f), Ok(p)) => f.starts_with(p),
        _ => false,
    }
}

/// Why a `package://` URI that [`resolve`] does not resolve was not opened, if it names a file
/// that is there but outside its package: `..` or a root in it, or a link out of the package.
/// `None`: the file is just not there.
pub(super) fn refused_why(uri: &str, roots: &[PathBuf]) -> Option<String> {
    if leaves_package(uri) {
        return Some(format!(
            "'{uri}' leaves its package's folder ('..' or a root inside a package:// URI): cosim opens no file outside a package"
        ));
    }
    let (pkg, inner) = uri.strip_prefix("package://")?.split_once('/')?;
    let link = roots.iter().find_map(|root| {
        [root.join(pkg).join(inner), root.join(inner)]
            .into_iter()
            .find(|p| p.is_file())
    })?;
    Some(format!(
        "'{uri}' ({}) is a link to a file outside its package: cosim opens no file outside a package",
        link.display()
    ))
}

/// The file a mesh URI names, if it exists. `package://PKG/REST` is looked up as `ROOT/PKG/REST`
/// and, for a root that is itself the package folder, `ROOT/REST` (never outside the package:
/// see [`leaves_package`]); `file://` is an absolute path; anything else is relative to the
/// URDF's folder.
pub(super) fn resolve(uri: &str, urdf_dir: &Path, roots: &[PathBuf]) -> Option<PathBuf> {
    if leaves_package(uri) {
        return None;
    }
    if let Some(rest) = uri.strip_prefix("package://") {
        let (pkg, inner) = rest.split_once('/')?;
        return roots.iter().find_map(|root| {
            let package = root.join(pkg);
            let nested = package.join(inner);
            if nested.is_file() {
                return stays_inside(&nested, &package).then_some(nested);
            }
            let own = root.file_name().is_some_and(|n| n == pkg);
            let direct = root.join(inner);
            (own && direct.is_file() && stays_inside(&direct, root)).then_some(direct)
        });
    }
    let path = match uri.strip_prefix("file://") {
        Some(abs) => PathBuf::from(abs),
        None => urdf_dir.join(uri),
    };
    path.is_file().then_some(path)
}

/// Runs the mesh parser `parse` of the file `path` (format `format`) through
/// [`crate::error::parse_guarded`]: a panic inside it, ours or a dependency's (mesh-loader's
/// COLLADA reader indexes its sources unchecked), is the file's error. Every call into a mesh
/// parser goes through here.
fn guarded<T>(
    path: &Path,
    format: &str,
    parse: impl FnOnce() -> Result<T, String>,
) -> Result<T, String> {
    crate::error::parse_guarded(parse).map_err(|e| match e {
        crate::error::Guarded::Failed(e) => e,
        crate::error::Guarded::Panicked(why) => {
            format!("the {format} parser failed on {} ({why})", path.display())
        }
    })
}

/// The mesh formats cosim can draw (rerun's `Asset3D`).
pub(super) fn drawable(path: &Path) -> bool {
    extension(path).is_some_and(|e| matches!(e.as_str(), "stl" | "obj" | "gltf" | "glb"))
}

fn extension(path: &Path) -> Option<String> {
    path.extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
}

/// Largest |coordinate| of a collision mesh's vertex, in the file's units (before the URDF's
/// scale): a kilometre in millimetres.
const MAX_VERTEX_COORDINATE: f64 = 1.0e6;

/// The vertices of an STL, OBJ or COLLADA (`.dae`) file, in its own frame (a COLLADA file's
/// `<unit>` and up axis applied, see [`collada`]). Errors name the file and what is wrong.
pub(super) fn vertices(path: &Path) -> Result<Vec<Vector3<f64>>, String> {
    let bytes = crate::error::read_bytes(path).map_err(|e| e.to_string())?;
    let in_file = |e: String| format!("{}: {e}", path.display());
    let out = match extension(path).as_deref() {
        Some("stl") => guarded(path, "STL", || stl_vertices(&bytes)).map_err(in_file)?,
        Some("obj") => guarded(path, "OBJ", || {
            obj_vertices(&String::from_utf8_lossy(&bytes))
        })
        .map_err(in_file)?,
        Some("dae") => collada(path, &bytes)?
            .0
            .into_iter()
            .map(|v| Vector3::new(v[0].into(), v[1].into(), v[2].into()))
            .collect(),
        _ => {
            return Err(format!(
                "{}: only STL, OBJ and COLLADA collision meshes can be read (convert it, or use a primitive)",
                path.display()
            ));
        }
    };
    if out.is_empty() {
        return Err(format!("{}: the mesh has no vertices", path.display()));
    }
    if out.iter().any(|v| !v.iter().all(|c| c.is_finite())) {
        return Err(format!(
            "{}: a vertex is not a finite number",
            path.display()
        ));
    }
    if let Some(v) = out.iter().find(|v| v.amax() > MAX_VERTEX_COORDINATE) {
        return Err(format!(
            "{}: the vertex ({}, {}, {}) is farther than {} from the mesh's origin (in the file's units, a kilometre in millimetres)",
            path.display(),
            crate::units::fmt_num(v.x),
            crate::units::fmt_num(v.y),
            crate::units::fmt_num(v.z),
            crate::units::fmt_num(MAX_VERTEX_COORDINATE)
        ));
    }
    Ok(out)
}

fn stl_vertices(bytes: &[u8]) -> Result<Vec<Vector3<f64>>, String> {
    // A binary STL is an 80-byte header, a triangle count, and 50 bytes per triangle. An ASCII one
    // starts with "solid" (some binary files do too, so the size decides).
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if n.checked_mul(50).and_then(|b| b.checked_add(84)) == Some(bytes.len()) {
            let f =
                |o: usize| f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]);
            let mut out = Vec::with_capacity(3 * n);
            for t in 0..n {
                for v in 0..3 {
                    let o = 84 + 50 * t + 12 + 12 * v;
                    out.push(Vector3::new(f(o).into(), f(o + 4).into(), f(o + 8).into()));
                }
            }
            return Ok(out);
        }
    }
    let text = String::from_utf8_lossy(bytes);
    let binary_size = |n: usize| {
        format!(
            "a binary STL whose header counts {n} triangles is 84 + 50 x {n} = {} bytes, this file has {} (truncated?)",
            84 + 50 * n as u128,
            bytes.len()
        )
    };
    let count = (bytes.len() >= 84)
        .then(|| u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize);
    if !text.trim_start().starts_with("solid") {
        return Err(match count {
            Some(n) => binary_size(n),
            None => format!(
                "not an STL file: {} bytes, shorter than a binary STL's 84-byte header, and not ASCII `solid`",
                bytes.len()
            ),
        });
    }
    let out: Vec<Vector3<f64>> = text
        .lines()
        .filter_map(|l| l.trim().strip_prefix("vertex "))
        .map(parse_xyz)
        .collect::<Result<_, _>>()?;
    if out.is_empty()
        && let Some(n) = count
    {
        // A binary STL's header may start with "solid" too.
        return Err(binary_size(n));
    }
    if !out.len().is_multiple_of(3) {
        return Err(format!(
            "an ASCII STL has 3 vertices per facet, this one {} (truncated?)",
            out.len()
        ));
    }
    Ok(out)
}

/// A triangle mesh: vertices (m) and triangles (indices into them).
pub(super) type Triangles = (Vec<[f32; 3]>, Vec<[u32; 3]>);

/// The triangles of a COLLADA file: vertices (its `<unit>` applied by `mesh-loader`, a `Y_UP` or
/// `X_UP` file turned to z up as ROS viewers do), triangles. An error names the file.
pub(super) fn collada(path: &Path, bytes: &[u8]) -> Result<Triangles, String> {
    if let Some(meter) = unit_meter(&String::from_utf8_lossy(bytes))
        && !(meter.is_finite() && meter > 0.0)
    {
        return Err(format!(
            "{}: its <unit meter=\"{}\"> must be a finite length > 0 m (the size of one of its units)",
            path.display(),
            crate::units::fmt_num(meter)
        ));
    }
    let scene = guarded(path, "COLLADA", || {
        mesh_loader::Loader::default()
            .merge_meshes(true)
            .load_collada_from_slice(bytes, path)
            .map_err(|e| e.to_string())
    })
    .map_err(|e| format!("{}: not a readable COLLADA file: {e}", path.display()))?;
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for m in scene.meshes {
        let base = vertices.len() as u32;
        vertices.extend(m.vertices);
        triangles.extend(m.faces.into_iter().map(|f| f.map(|i| i + base)));
    }
    let up = up_axis(&String::from_utf8_lossy(bytes));
    for v in &mut vertices {
        *v = turn_up(*v, up);
    }
    if vertices.is_empty() || triangles.is_empty() {
        return Err(format!(
            "{}: the COLLADA file has no triangles",
            path.display()
        ));
    }
    if triangles
        .iter()
        .flatten()
        .any(|&i| i as usize >= vertices.len())
    {
        return Err(format!(
            "{}: a triangle indexes a missing vertex",
            path.display()
        ));
    }
    if vertices.iter().flatten().any(|c| !c.is_finite()) {
        return Err(format!(
            "{}: a vertex is not a finite number",
            path.display()
        ));
    }
    Ok((vertices, triangles))
}

/// A vertex of a COLLADA file declaring `up` ('X', 'Y' or 'Z') in a Z-up frame: the root turns
/// assimp (hence RViz) applies: Y up (x, y, z) -> (x, -z, y), X up (x, y, z) -> (-y, x, z).
fn turn_up<T: Copy + std::ops::Neg<Output = T>>(v: [T; 3], up: char) -> [T; 3] {
    match up {
        'Y' => [v[0], -v[2], v[1]],
        'X' => [-v[1], v[0], v[2]],
        _ => v,
    }
}

/// The turn back: a vertex read with the declared up axis applied, as the file wrote it.
fn unturn_up(v: Vector3<f64>, up: char) -> Vector3<f64> {
    match up {
        'Y' => Vector3::new(v.x, v.z, -v.y),
        'X' => Vector3::new(v.y, -v.x, v.z),
        _ => v,
    }
}

/// A COLLADA file's declared up axis and its vertices as written.
pub(super) type AsWritten = (char, Vec<Vector3<f64>>);

/// For a COLLADA file that declares an up axis other than Z: the axis and its vertices as
/// written (without the turn [`vertices`] applies); `None` for any other file.
pub(super) fn dae_as_written(path: &Path) -> Result<Option<AsWritten>, String> {
    if extension(path).as_deref() != Some("dae") {
        return Ok(None);
    }
    let bytes = crate::error::read_bytes(path).map_err(|e| e.to_string())?;
    let up = up_axis(&String::from_utf8_lossy(&bytes));
    if up == 'Z' {
        return Ok(None);
    }
    let turned = vertices(path)?;
    Ok(Some((
        up,
        turned.into_iter().map(|v| unturn_up(v, up)).collect(),
    )))
}

/// The `meter` of a COLLADA file's `<unit>`, when it declares one (`NaN` when it is not a
/// number).
fn unit_meter(text: &str) -> Option<f64> {
    let (_, rest) = text.split_once("<unit")?;
    let tag = &rest[..rest.find('>')?];
    let (_, value) = tag.split_once("meter=")?;
    let quote = value.chars().next().filter(|c| *c == '"' || *c == '\'')?;
    let value = &value[1..];
    let end = value.find(quote)?;
    Some(value[..end].trim().parse().unwrap_or(f64::NAN))
}

/// The up axis a COLLADA file's `<asset>` declares: 'X', 'Y' or 'Z' (the default).
fn up_axis(text: &str) -> char {
    text.split_once("<up_axis>")
        .and_then(|(_, rest)| rest.trim_start().chars().next())
        .filter(|c| matches!(c, 'X' | 'Y'))
        .unwrap_or('Z')
}

/// Whether a mesh file is COLLADA (`.dae`): cosim reads its triangles ([`collada`]) and the
/// recording draws them as a triangle mesh.
pub(super) fn is_collada(path: &Path) -> bool {
    extension(path).is_some_and(|e| e == "dae")
}

fn obj_vertices(text: &str) -> Result<Vec<Vector3<f64>>, String> {
    text.lines()
        .filter_map(|l| l.trim().strip_prefix("v "))
        .map(parse_xyz)
        .collect()
}

fn parse_xyz(s: &str) -> Result<Vector3<f64>, String> {
    let v: Vec<f64> = s
        .split_whitespace()
        .take(3)
        .map(|t| {
            t.parse::<f64>()
                .map_err(|e| format!("bad vertex {s:?}: {e}"))
        })
        .collect::<Result<_, _>>()?;
    match v.as_slice() {
        [x, y, z] => Ok(Vector3::new(*x, *y, *z)),
        _ => Err(format!("bad vertex {s:?}: expected three numbers")),
    }
}

/// The bytes of a mesh file the recording draws as it is (STL, OBJ, glTF, GLB), read once and
/// checked to parse: an error names the file and what is wrong. Only bytes that passed here
/// are logged to a recording (a file that is not a mesh, whatever its name, never reaches it).
pub(crate) fn drawable_bytes(path: &Path) -> Result<Vec<u8>, String> {
    let bytes = crate::error::read_bytes(path).map_err(|e| e.to_string())?;
    let in_file = |e: String| format!("{}: {e}", path.display());
    match extension(path).as_deref() {
        Some("stl") => {
            let vs = guarded(path, "STL", || stl_vertices(&bytes)).map_err(in_file)?;
            triangles_finite(&vs).map_err(in_file)?;
        }
        Some("obj") => {
            guarded(path, "OBJ", || obj_faces(&String::from_utf8_lossy(&bytes))).map_err(in_file)?
        }
        Some("gltf") => guarded(path, "glTF", || {
            gltf_json(&bytes, false).map_err(|e| format!("not a drawable glTF file: {e}"))
        })
        .map_err(in_file)?,
        Some("glb") => guarded(path, "GLB", || {
            glb(&bytes).map_err(|e| format!("not a drawable GLB file: {e}"))
        })
        .map_err(in_file)?,
        _ => return Err(in_file("not a format cosim draws".into())),
    }
    Ok(bytes)
}

/// At least one triangle, every vertex finite.
fn triangles_finite(vs: &[Vector3<f64>]) -> Result<(), String> {
    if vs.is_empty() {
        return Err("the mesh has no triangles".into());
    }
    if vs.iter().any(|v| !v.iter().all(|c| c.is_finite())) {
        return Err("a vertex is not a finite number".into());
    }
    Ok(())
}

/// An OBJ file's vertices checked, and at least one face whose indices name vertices.
fn obj_faces(text: &str) -> Result<(), String> {
    let vs = obj_vertices(text)?;
    if vs.is_empty() {
        return Err("not an OBJ mesh: no `v x y z` vertex line".into());
    }
    triangles_finite(&vs)?;
    let n = vs.len() as i64;
    let mut faces = 0usize;
    for l in text.lines() {
        let Some(rest) = l.trim().strip_prefix("f ") else {
            continue;
        };
        let idx: Vec<&str> = rest.split_whitespace().collect();
        let ok = idx.len() >= 3
            && idx.iter().all(|t| {
                t.split('/')
                    .next()
                    .and_then(|i| i.parse::<i64>().ok())
                    .is_some_and(|i| (1..=n).contains(&i) || (-n..=-1).contains(&i))
            });
        if !ok {
            return Err(format!(
                "bad face {:?}: three or more indices of its {n} vertices expected",
                rest.trim()
            ));
        }
        faces += 1;
    }
    if faces == 0 {
        return Err("not an OBJ mesh: no `f` face line".into());
    }
    Ok(())
}

/// A glTF document's JSON checked for what a viewer needs to draw it: an `asset` with its
/// `version`, a mesh, and buffers and images inside the file (a `data:` URI, or a GLB's binary
/// chunk when `has_bin`): the recording carries the file alone.
fn gltf_json(json: &[u8], has_bin: bool) -> Result<(), String> {
    let doc: serde_json::Value =
        serde_json::from_slice(json).map_err(|e| format!("its JSON does not parse ({e})"))?;
    if !doc
        .get("asset")
        .and_then(|a| a.get("version"))
        .is_some_and(|v| v.is_string())
    {
        return Err("no `asset.version`".into());
    }
    if doc
        .get("meshes")
        .and_then(|m| m.as_array())
        .is_none_or(|m| m.is_empty())
    {
        return Err("no mesh in `meshes`".into());
    }
    for kind in ["buffers", "images"] {
        for (k, b) in doc
            .get(kind)
            .and_then(|b| b.as_array())
            .into_iter()
            .flatten()
            .enumerate()
        {
            match b.get("uri").and_then(|u| u.as_str()) {
                Some(u) if u.starts_with("data:") => {}
                Some(u) => {
                    return Err(format!(
                        "{kind}[{k}] is the separate file {u:?} (the recording carries the file alone: embed it, or use GLB)"
                    ));
                }
                None if kind == "buffers" && !has_bin => {
                    return Err(format!(
                        "{kind}[{k}] has no `uri` and there is no binary chunk"
                    ));
                }
                None => {}
            }
        }
    }
    Ok(())
}

/// A binary glTF (GLB 2): its 12-byte header, whose length is the file's, then a JSON chunk
/// checked by [`gltf_json`], then an optional binary chunk.
fn glb(bytes: &[u8]) -> Result<(), String> {
    let u32_at = |o: usize| {
        bytes
            .get(o..o + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
    };
    if bytes.get(..4) != Some(b"glTF") {
        return Err("it does not start with the `glTF` magic".into());
    }
    if u32_at(4) != Some(2) {
        return Err("not version 2".into());
    }
    if u32_at(8) != Some(bytes.len()) {
        return Err(format!(
            "its header declares {} bytes, the file has {} (truncated?)",
            u32_at(8).unwrap_or(0),
            bytes.len()
        ));
    }
    const JSON: usize = 0x4E4F_534A;
    const BIN: usize = 0x004E_4942;
    let json_len = u32_at(12).ok_or("no JSON chunk")?;
    if u32_at(16) != Some(JSON) {
        return Err("its first chunk is not JSON".into());
    }
    let json = bytes
        .get(20..20usize.saturating_add(json_len))
        .ok_or("its JSON chunk runs past the end (truncated?)")?;
    let next = 20 + json_len;
    let has_bin = match (u32_at(next), u32_at(next + 4)) {
        (Some(len), Some(BIN)) => {
            if bytes.len() - (next + 8) < len {
                return Err("its binary chunk runs past the end (truncated?)".into());
            }
            true
        }
        _ => false,
    };
    gltf_json(json, has_bin)
}
