//! Finds the first non-finite number in anything serialisable, with its path
//! (`comparison.slip[0].max_slip_speed_mps`). JSON has no NaN or infinity (serde_json writes
//! `null`, indistinguishable from "not available"), so a result holding one must not be written.

use serde::Serialize;
use serde::ser;

/// The path (below `root`) and value of the first non-finite number in `value`, if any.
///
/// A first walk only looks at the numbers; the path is traced (a second walk) only when one is
/// not finite, which almost never happens: the traced walk cost twice the plain one.
pub(crate) fn first_non_finite(root: &str, value: &impl Serialize) -> Option<(String, f64)> {
    walk(root, value, false)?;
    walk(root, value, true)
}

fn walk(root: &str, value: &impl Serialize, track: bool) -> Option<(String, f64)> {
    let mut found = None;
    let mut path = root.to_string();
    let _ = value.serialize(Finder {
        path: &mut path,
        found: &mut found,
        track,
    });
    found
}

/// An "error" that stops the walk.
#[derive(Debug)]
struct Stop;
impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("stop")
    }
}
impl std::error::Error for Stop {}
impl ser::Error for Stop {
    fn custom<T: std::fmt::Display>(_: T) -> Self {
        Stop
    }
}

/// The walk's state: the path so far (extended and cut back in place, so that the walk does not
/// allocate per number) and the finding.
struct Finder<'a> {
    path: &'a mut String,
    found: &'a mut Option<(String, f64)>,
    /// Whether the path is traced (else it stays the root).
    track: bool,
}

impl Finder<'_> {
    fn float(self, v: f64) -> Result<(), Stop> {
        if v.is_finite() {
            Ok(())
        } else {
            *self.found = Some((self.path.clone(), v));
            Err(Stop)
        }
    }
}

/// A sequence, tuple, map or struct being walked.
struct Compound<'a> {
    finder: Finder<'a>,
    index: usize,
    key: String,
}

impl Compound<'_> {
    fn below<T: Serialize + ?Sized>(
        &mut self,
        v: &T,
        extend: impl FnOnce(&mut String),
    ) -> Result<(), Stop> {
        let track = self.finder.track;
        let len = self.finder.path.len();
        if track {
            extend(self.finder.path);
        }
        let r = v.serialize(Finder {
            path: &mut *self.finder.path,
            found: &mut *self.finder.found,
            track,
        });
        self.finder.path.truncate(len);
        r
    }
    fn element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Stop> {
        let i = self.index;
        self.index += 1;
        self.below(v, |p| push_index(p, i))
    }
    fn field<T: Serialize + ?Sized>(&mut self, key: &str, v: &T) -> Result<(), Stop> {
        self.below(v, |p| {
            if !p.is_empty() {
                p.push('.');
            }
            p.push_str(key);
        })
    }
}

/// Appends `[i]` to `p` (the walk does this for every element: without the formatting
/// machinery, which cost more than the walk itself).
fn push_index(p: &mut String, i: usize) {
    let mut digits = [0u8; 20];
    let mut n = i;
    let mut k = digits.len();
    loop {
        k -= 1;
        digits[k] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    p.push('[');
    p.push_str(std::str::from_utf8(&digits[k..]).expect("ASCII digits"));
    p.push(']');
}

macro_rules! ignore {
    ($($name:ident: $t:ty),*) => {
        $(fn $name(self, _: $t) -> Result<(), Stop> { Ok(()) })*
    };
}

/// The serializer methods that open a compound (sequence, tuple, map, struct, variants): each
/// walks the compound's elements with [`Finder::compound`].
macro_rules! compound {
    ($ret:ty; $($name:ident($($arg:ty),*)),*) => {
        $(fn $name(self, $(_: $arg),*) -> Result<$ret, Stop> { Ok(self.compound()) })*
    };
}

impl<'a> ser::Serializer for Finder<'a> {
    type Ok = ();
    type Error = Stop;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    ignore!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
        serialize_u64: u64, serialize_char: char, serialize_str: &str, serialize_bytes: &[u8],
        serialize_unit_struct: &'static str);

    fn serialize_f32(self, v: f32) -> Result<(), Stop> {
        self.float(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), Stop> {
        self.float(v)
    }
    fn serialize_none(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<(), Stop> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<(), Stop> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        v: &T,
    ) -> Result<(), Stop> {
        v.serialize(self)
    }
    compound!(Compound<'a>; serialize_seq(Option<usize>), serialize_tuple(usize),
        serialize_tuple_struct(&'static str, usize),
        serialize_tuple_variant(&'static str, u32, &'static str, usize),
        serialize_map(Option<usize>), serialize_struct(&'static str, usize),
        serialize_struct_variant(&'static str, u32, &'static str, usize));
}

impl<'a> Finder<'a> {
    fn compound(self) -> Compound<'a> {
        Compound {
            finder: self,
            index: 0,
            key: String::new(),
        }
    }
}

macro_rules! elements {
    ($($tr:ident :: $m:ident),*) => {
        $(impl ser::$tr for Compound<'_> {
            type Ok = ();
            type Error = Stop;
            fn $m<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Stop> {
                self.element(v)
            }
            fn end(self) -> Result<(), Stop> {
                Ok(())
            }
        })*
    };
}
elements!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

macro_rules! fields {
    ($($tr:ident),*) => {
        $(impl ser::$tr for Compound<'_> {
            type Ok = ();
            type Error = Stop;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                key: &'static str,
                v: &T,
            ) -> Result<(), Stop> {
                self.field(key, v)
            }
            fn end(self) -> Result<(), Stop> {
                Ok(())
            }
        })*
    };
}
fields!(SerializeStruct, SerializeStructVariant);

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, k: &T) -> Result<(), Stop> {
        if !self.finder.track {
            self.index += 1;
            return Ok(());
        }
        // Keys are strings here (JSON); anything else is named by its position.
        self.key = serde_json::to_value(k)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_else(|| format!("[{}]", self.index));
        self.index += 1;
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Stop> {
        let key = std::mem::take(&mut self.key);
        self.field(&key, v)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::first_non_finite;

    #[test]
    fn the_path_names_every_index_down_to_the_number() {
        let mut rows = vec![[1.0, 2.0]; 123_457];
        assert_eq!(first_non_finite("x", &rows), None);
        rows[123_456][1] = f64::NAN;
        let (path, v) = first_non_finite("x", &rows).unwrap();
        assert_eq!(path, "x[123456][1]");
        assert!(v.is_nan());
        rows[0][0] = f64::INFINITY;
        assert_eq!(
            first_non_finite("x", &rows),
            Some(("x[0][0]".to_string(), f64::INFINITY))
        );
    }
}
