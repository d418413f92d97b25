//! The header of a row type that nests structs. The csv crate writes a nested struct's values in
//! place of the field (`a, b: { c, d }, e` is the record `a, c, d, e`) but refuses to write a
//! header for it, so the column names come from this serializer instead: it walks a value's
//! shape and records the field names, a struct-valued field contributing its own fields.
use serde::ser::{self, Impossible, Serialize, SerializeStruct, Serializer};
use std::fmt;

/// What a value turned out to be.
enum Shape {
    /// One cell: its field's name is the column.
    Cell,
    /// A struct: its fields are the columns.
    Struct(Vec<String>),
}

#[derive(Debug)]
struct NotARow(String);

impl fmt::Display for NotARow {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for NotARow {}

impl ser::Error for NotARow {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        NotARow(msg.to_string())
    }
}

/// The column names of `row` (a struct whose fields are cells or structs of cells); None for
/// any other value.
pub fn column_names<T: Serialize>(row: &T) -> Option<Vec<String>> {
    match row.serialize(Probe) {
        Ok(Shape::Struct(names)) => Some(names),
        _ => None,
    }
}

struct Probe;

struct Fields(Vec<String>);

impl SerializeStruct for Fields {
    type Ok = Shape;
    type Error = NotARow;

    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), NotARow> {
        match value.serialize(Probe)? {
            Shape::Cell => self.0.push(key.to_string()),
            Shape::Struct(inner) => self.0.extend(inner),
        }
        Ok(())
    }

    fn end(self) -> Result<Shape, NotARow> {
        Ok(Shape::Struct(self.0))
    }
}

fn not_a_cell(what: &str) -> NotARow {
    NotARow(format!("a {what} is not a CSV cell"))
}

/// Scalars are one cell each.
macro_rules! cells {
    ($($method:ident($t:ty)),* $(,)?) => {
        $(fn $method(self, _: $t) -> Result<Shape, NotARow> {
            Ok(Shape::Cell)
        })*
    };
}

impl Serializer for Probe {
    type Ok = Shape;
    type Error = NotARow;
    type SerializeSeq = Impossible<Shape, NotARow>;
    type SerializeTuple = Impossible<Shape, NotARow>;
    type SerializeTupleStruct = Impossible<Shape, NotARow>;
    type SerializeTupleVariant = Impossible<Shape, NotARow>;
    type SerializeMap = Impossible<Shape, NotARow>;
    type SerializeStruct = Fields;
    type SerializeStructVariant = Impossible<Shape, NotARow>;

    cells!(
        serialize_bool(bool),
        serialize_i8(i8),
        serialize_i16(i16),
        serialize_i32(i32),
        serialize_i64(i64),
        serialize_u8(u8),
        serialize_u16(u16),
        serialize_u32(u32),
        serialize_u64(u64),
        serialize_f32(f32),
        serialize_f64(f64),
        serialize_char(char),
        serialize_str(&str),
        serialize_bytes(&[u8]),
        serialize_unit_struct(&'static str),
    );
    fn serialize_none(self) -> Result<Shape, NotARow> {
        Ok(Shape::Cell)
    }
    /// An optional cell (the rows have no optional structs).
    fn serialize_some<T: ?Sized + Serialize>(self, _: &T) -> Result<Shape, NotARow> {
        Ok(Shape::Cell)
    }
    fn serialize_unit(self) -> Result<Shape, NotARow> {
        Ok(Shape::Cell)
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
    ) -> Result<Shape, NotARow> {
        Ok(Shape::Cell)
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<Shape, NotARow> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<Shape, NotARow> {
        Err(not_a_cell("enum variant with data"))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, NotARow> {
        Err(not_a_cell("sequence"))
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, NotARow> {
        Err(not_a_cell("tuple"))
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, NotARow> {
        Err(not_a_cell("tuple struct"))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, NotARow> {
        Err(not_a_cell("tuple variant"))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, NotARow> {
        Err(not_a_cell("map"))
    }
    fn serialize_struct(self, _: &'static str, len: usize) -> Result<Fields, NotARow> {
        Ok(Fields(Vec::with_capacity(len)))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, NotARow> {
        Err(not_a_cell("struct variant"))
    }
}
