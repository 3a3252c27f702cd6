//! A light scan of the URDF's XML before urdf-rs reads it: each element's name, attributes, line
//! and byte span, outside comments. It bounds the nesting depth (urdf-rs's XML reader recurses
//! once per level: 20 000 levels overflow its stack), tells whether the file needs xacro, and
//! finds the element a urdf-rs error comes from (urdf-rs names none).

use crate::error::FieldError;

/// The deepest nesting cosim reads, in elements below `<robot>`'s parent. A URDF nests about 6
/// deep (`robot/link/collision/geometry/mesh`), a `<gazebo>` plugin block a few more.
pub(super) const MAX_DEPTH: usize = 100;

/// One element of the file.
#[derive(Debug)]
pub(super) struct Element<'a> {
    pub(super) name: &'a str,
    pub(super) attrs: Vec<(&'a str, &'a str)>,
    /// 1-based line of its `<`.
    pub(super) line: usize,
    pub(super) parent: Option<usize>,
    pub(super) children: Vec<usize>,
    /// Byte offsets: its `<`, the end of its start tag, and the end of the element.
    pub(super) start: usize,
    pub(super) open_end: usize,
    pub(super) end: usize,
}

impl Element<'_> {
    fn attr(&self, name: &str) -> Option<&str> {
        self.attrs.iter().find(|(n, _)| *n == name).map(|(_, v)| *v)
    }
}

/// The elements of a file in document order (the root first) and its text outside tags.
#[derive(Debug)]
pub(super) struct Scan<'a> {
    pub(super) elements: Vec<Element<'a>>,
    /// Character data outside comments: (line, text).
    texts: Vec<(usize, &'a str)>,
}

/// Why the scan stopped.
#[derive(Debug, PartialEq)]
pub(super) enum ScanError {
    /// The elements nest deeper than [`MAX_DEPTH`]; the line of the first one too deep.
    TooDeep(usize),
    /// Not well-formed XML (urdf-rs says how).
    Malformed,
}

/// Line numbers of byte offsets.
struct Lines(Vec<usize>);

impl Lines {
    fn new(text: &str) -> Lines {
        Lines(text.match_indices('\n').map(|(k, _)| k).collect())
    }
    fn of(&self, offset: usize) -> usize {
        1 + self.0.partition_point(|&k| k < offset)
    }
}

fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n')
}

/// Scans `text`; stops at the first element deeper than [`MAX_DEPTH`].
pub(super) fn scan(text: &str) -> Result<Scan<'_>, ScanError> {
    let b = text.as_bytes();
    let lines = Lines::new(text);
    let find = |from: usize, pat: &str| text[from..].find(pat).map(|k| from + k);
    let mut elements: Vec<Element> = Vec::new();
    let mut texts = Vec::new();
    let mut stack: Vec<usize> = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i] != b'<' {
            let j = find(i, "<").unwrap_or(b.len());
            if !stack.is_empty() {
                texts.push((lines.of(i), &text[i..j]));
            }
            i = j;
            continue;
        }
        let rest = &text[i..];
        if rest.starts_with("<!--") {
            i = find(i + 4, "-->").ok_or(ScanError::Malformed)? + 3;
        } else if rest.starts_with("<![CDATA[") {
            let j = find(i + 9, "]]>").ok_or(ScanError::Malformed)?;
            texts.push((lines.of(i), &text[i + 9..j]));
            i = j + 3;
        } else if rest.starts_with("<?") {
            i = find(i + 2, "?>").ok_or(ScanError::Malformed)? + 2;
        } else if rest.starts_with("<!") {
            i = skip_declaration(b, i)?;
        } else if rest.starts_with("</") {
            let j = find(i, ">").ok_or(ScanError::Malformed)?;
            let name = text[i + 2..j].trim();
            let open = stack.pop().ok_or(ScanError::Malformed)?;
            if elements[open].name != name {
                return Err(ScanError::Malformed);
            }
            elements[open].end = j + 1;
            i = j + 1;
        } else {
            let (name, attrs, open_end, closed) = start_tag(text, i)?;
            if stack.len() >= MAX_DEPTH {
                return Err(ScanError::TooDeep(lines.of(i)));
            }
            let k = elements.len();
            let parent = stack.last().copied();
            if let Some(p) = parent {
                elements[p].children.push(k);
            } else if !elements.is_empty() {
                return Err(ScanError::Malformed);
            }
            elements.push(Element {
                name,
                attrs,
                line: lines.of(i),
                parent,
                children: Vec::new(),
                start: i,
                open_end,
                end: open_end,
            });
            if !closed {
                stack.push(k);
            }
            i = open_end;
        }
    }
    if !stack.is_empty() || elements.is_empty() {
        return Err(ScanError::Malformed);
    }
    Ok(Scan { elements, texts })
}

/// The end of a `<!DOCTYPE ...>` (with its internal subset in brackets) that starts at `i`.
fn skip_declaration(b: &[u8], mut i: usize) -> Result<usize, ScanError> {
    let (mut brackets, mut quote) = (0usize, None);
    while i < b.len() {
        match (quote, b[i]) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, c @ (b'"' | b'\'')) => quote = Some(c),
            (None, b'[') => brackets += 1,
            (None, b']') => brackets = brackets.saturating_sub(1),
            (None, b'>') if brackets == 0 => return Ok(i + 1),
            _ => {}
        }
        i += 1;
    }
    Err(ScanError::Malformed)
}

type StartTag<'a> = (&'a str, Vec<(&'a str, &'a str)>, usize, bool);

/// The start tag at `i`: its name, attributes, the offset after its `>`, and whether it closes
/// itself (`/>`).
fn start_tag(text: &str, i: usize) -> Result<StartTag<'_>, ScanError> {
    let b = text.as_bytes();
    let mut k = i + 1;
    while k < b.len() && !is_space(b[k]) && b[k] != b'/' && b[k] != b'>' {
        k += 1;
    }
    let name = &text[i + 1..k];
    if name.is_empty() {
        return Err(ScanError::Malformed);
    }
    let mut attrs = Vec::new();
    loop {
        while k < b.len() && is_space(b[k]) {
            k += 1;
        }
        match b.get(k) {
            None => return Err(ScanError::Malformed),
            Some(b'>') => return Ok((name, attrs, k + 1, false)),
            Some(b'/') if b.get(k + 1) == Some(&b'>') => return Ok((name, attrs, k + 2, true)),
            Some(_) => {}
        }
        let a = k;
        while k < b.len() && !is_space(b[k]) && b[k] != b'=' && b[k] != b'>' && b[k] != b'/' {
            k += 1;
        }
        let attr = &text[a..k];
        while k < b.len() && is_space(b[k]) {
            k += 1;
        }
        if attr.is_empty() || b.get(k) != Some(&b'=') {
            return Err(ScanError::Malformed);
        }
        k += 1;
        while k < b.len() && is_space(b[k]) {
            k += 1;
        }
        let q = *b.get(k).ok_or(ScanError::Malformed)?;
        if q != b'"' && q != b'\'' {
            return Err(ScanError::Malformed);
        }
        let end = text[k + 1..].find(q as char).ok_or(ScanError::Malformed)? + k + 1;
        attrs.push((attr, &text[k + 1..end]));
        k = end + 1;
    }
}

impl Scan<'_> {
    /// Where the file needs xacro, in words (`line 3: <xacro:property>`): a `xacro:` element or a
    /// `${...}` / `$(...)` substitution in an attribute or text, outside comments. A namespace
    /// declaration (`xmlns:xacro` on `<robot>`) needs nothing.
    pub(super) fn needs_xacro(&self) -> Option<String> {
        let substitution = |s: &str| s.contains("${") || s.contains("$(");
        let element = self.elements.iter().find_map(|e| {
            if e.name.starts_with("xacro:") {
                return Some((e.line, format!("line {}: <{}>", e.line, e.name)));
            }
            e.attrs
                .iter()
                .find(|(_, v)| substitution(v))
                .map(|(a, v)| (e.line, format!("line {}: <{} {a}=\"{v}\">", e.line, e.name)))
        });
        let text = self
            .texts
            .iter()
            .find(|(_, t)| substitution(t))
            .map(|(line, t)| (*line, format!("line {line}: \"{}\"", t.trim())));
        match (element, text) {
            (Some(a), Some(b)) => Some(if a.0 <= b.0 { a.1 } else { b.1 }),
            (a, b) => a.or(b).map(|x| x.1),
        }
    }

    /// The root element's name.
    pub(super) fn root_name(&self) -> &str {
        self.elements[0].name
    }

    /// The element path of element `k` for a message, with its line:
    /// `link 'base'.collision[0].geometry.box (line 12)`. A `link`, `joint` or `material` below
    /// the root is named by its `name`; `visual` and `collision` carry their index among their
    /// siblings of the same name.
    pub(super) fn path(&self, k: usize) -> String {
        let mut parts = Vec::new();
        let mut at = k;
        while let Some(parent) = self.elements[at].parent {
            let e = &self.elements[at];
            let part = if self.elements[parent].parent.is_none() {
                match e.attr("name") {
                    Some(n) => format!("{} '{n}'", e.name),
                    None => e.name.to_string(),
                }
            } else if matches!(e.name, "visual" | "collision") {
                let index = self.elements[parent]
                    .children
                    .iter()
                    .take_while(|c| **c != at)
                    .filter(|c| self.elements[**c].name == e.name)
                    .count();
                format!("{}[{index}]", e.name)
            } else {
                e.name.to_string()
            };
            parts.push(part);
            at = parent;
        }
        parts.reverse();
        let path = if parts.is_empty() {
            self.elements[k].name.to_string()
        } else {
            parts.join(".")
        };
        format!("{path} (line {})", self.elements[k].line)
    }

    /// Every element below the root that urdf-rs cannot read alone, each with the sub-element or
    /// attribute the error names where the scan can tell: `urdf-rs` reads each `<link>`,
    /// `<joint>` and `<material>` in a `<robot>` of its own (with the file's root attributes).
    /// Empty when every element reads alone (the error is in the root or between elements).
    pub(super) fn locate(&self, text: &str) -> Vec<FieldError> {
        let root = &self.elements[0];
        let open = &text[root.start..root.open_end];
        let open = match open.strip_suffix("/>") {
            Some(head) => format!("{head}>"),
            None => open.to_string(),
        };
        root.children
            .iter()
            .filter(|c| matches!(self.elements[**c].name, "link" | "joint" | "material"))
            .filter_map(|&c| {
                let e = &self.elements[c];
                let alone = format!("{open}{}</{}>", &text[e.start..e.end], root.name);
                let error = urdf_rs::read_from_string(&alone).err()?.to_string();
                // serde-xml-rs prefixes its messages with "custom: ".
                let message = error.strip_prefix("custom: ").unwrap_or(&error).to_string();
                let (at, attr) = self.culprit(c, &message);
                let field = match attr {
                    Some(a) => self.path(at).replacen(" (line", &format!(".{a} (line"), 1),
                    None => self.path(at),
                };
                Some(FieldError::new(field, message))
            })
            .collect()
    }

    /// The element below `top` (or `top`) and the attribute that urdf-rs's `message` is about:
    /// a number that does not parse, or a missing required attribute or child element. `top`
    /// itself when the scan cannot tell.
    fn culprit(&self, top: usize, message: &str) -> (usize, Option<String>) {
        let below = self.descendants(top);
        let number = |v: &str| {
            let v = v.trim();
            !v.is_empty() && v.split_whitespace().all(|x| x.parse::<f64>().is_ok())
        };
        if message.contains("float") || message.contains("number") {
            for &k in &below {
                let e = &self.elements[k];
                if let Some((a, _)) = e
                    .attrs
                    .iter()
                    .find(|(a, v)| NUMERIC_ATTRS.contains(a) && !number(v))
                {
                    return (k, Some(a.to_string()));
                }
            }
        }
        if let Some(field) = message
            .split("missing field `")
            .nth(1)
            .and_then(|r| r.split('`').next())
        {
            for &k in &below {
                let e = &self.elements[k];
                let needs_attr = REQUIRED
                    .iter()
                    .any(|(el, attrs)| *el == e.name && attrs.contains(&field));
                let needs_child = REQUIRED_CHILDREN
                    .iter()
                    .any(|(el, children)| *el == e.name && children.contains(&field));
                let has_child = e.children.iter().any(|c| self.elements[*c].name == field);
                if (needs_attr && e.attr(field).is_none()) || (needs_child && !has_child) {
                    return (k, needs_attr.then(|| field.to_string()));
                }
            }
        }
        (top, None)
    }

    /// `k` and every element below it, in document order.
    fn descendants(&self, k: usize) -> Vec<usize> {
        let mut out = vec![k];
        let mut at = 0;
        while at < out.len() {
            let children = self.elements[out[at]].children.clone();
            out.splice(at + 1..at + 1, children);
            at += 1;
        }
        out
    }
}

/// The URDF attributes that hold numbers.
const NUMERIC_ATTRS: &[&str] = &[
    "xyz",
    "rpy",
    "value",
    "ixx",
    "ixy",
    "ixz",
    "iyy",
    "iyz",
    "izz",
    "radius",
    "length",
    "size",
    "scale",
    "rgba",
    "lower",
    "upper",
    "effort",
    "velocity",
    "damping",
    "friction",
    "rising",
    "falling",
    "multiplier",
    "offset",
];

/// The attributes URDF requires of an element.
const REQUIRED: &[(&str, &[&str])] = &[
    ("link", &["name"]),
    ("joint", &["name", "type"]),
    ("axis", &["xyz"]),
    ("mass", &["value"]),
    ("inertia", &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]),
    ("box", &["size"]),
    ("cylinder", &["radius", "length"]),
    ("capsule", &["radius", "length"]),
    ("sphere", &["radius"]),
    ("mesh", &["filename"]),
    ("parent", &["link"]),
    ("child", &["link"]),
    ("color", &["rgba"]),
    ("texture", &["filename"]),
    ("limit", &["velocity"]),
];

/// The child elements URDF requires of an element.
const REQUIRED_CHILDREN: &[(&str, &[&str])] = &[
    ("joint", &["parent", "child"]),
    ("inertial", &["mass", "inertia"]),
    ("visual", &["geometry"]),
    ("collision", &["geometry"]),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_hide_xacro_and_a_namespace_needs_nothing() {
        let text = "<?xml version=\"1.0\"?>\n<robot name=\"r\" xmlns:xacro=\"http://ros.org/wiki/xacro\">\n<!-- <xacro:include filename=\"$(find p)/x.xacro\"/> -->\n<link name=\"a\"/>\n</robot>\n";
        let s = scan(text).unwrap();
        assert_eq!(s.root_name(), "robot");
        assert_eq!(s.needs_xacro(), None);
        let text = "<robot name=\"r\">\n<link name=\"a\">\n<visual><origin xyz=\"${x} 0 0\"/></visual>\n</link>\n</robot>";
        assert_eq!(
            scan(text).unwrap().needs_xacro().as_deref(),
            Some("line 3: <origin xyz=\"${x} 0 0\">")
        );
        let text = "<robot name=\"r\">\n<xacro:property name=\"x\" value=\"1\"/>\n</robot>";
        assert_eq!(
            scan(text).unwrap().needs_xacro().as_deref(),
            Some("line 2: <xacro:property>")
        );
    }

    #[test]
    fn nesting_is_bounded_and_paths_name_the_element_and_line() {
        let deep = format!(
            "{}{}",
            "<a>".repeat(MAX_DEPTH + 1),
            "</a>".repeat(MAX_DEPTH + 1)
        );
        assert_eq!(scan(&deep).unwrap_err(), ScanError::TooDeep(1));
        let text = "<robot name=\"r\">\n<link name=\"s\">\n<collision><geometry><box size=\"0 0 0\"/></geometry></collision>\n<collision>\n<geometry><sphere radius=\"1\"/></geometry></collision>\n</link>\n</robot>";
        let s = scan(text).unwrap();
        let sphere = s.elements.iter().position(|e| e.name == "sphere").unwrap();
        assert_eq!(
            s.path(sphere),
            "link 's'.collision[1].geometry.sphere (line 5)"
        );
    }

    #[test]
    fn urdf_rs_errors_are_located_at_their_element() {
        let text = "<robot name=\"r\">\n<link name=\"a\"><inertial><mass value=\"\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n<link name=\"b\"/>\n<joint name=\"j\" type=\"continuous\">\n<parent link=\"a\"/><child link=\"b\"/>\n<axis xzy=\"0 1 0\"/>\n</joint>\n</robot>";
        assert!(urdf_rs::read_from_string(text).is_err());
        let found = scan(text).unwrap().locate(text);
        let fields: Vec<&str> = found.iter().map(|p| p.field.as_str()).collect();
        assert_eq!(
            fields,
            [
                "link 'a'.inertial.mass.value (line 2)",
                "joint 'j'.axis.xyz (line 6)"
            ],
            "{found:?}"
        );
    }
}
