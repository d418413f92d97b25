//! Reader for PyTorch `torch.save(state_dict)` files (zip archive + pickle protocol 2),
//! because libtorch's C++ loaders reachable from tch expect TorchScript / `_save_parameters`
//! archives and reject a plain pickled OrderedDict (and the upstream file's tensors are
//! tagged `cuda:0`). Only what state_dicts use is supported: an OrderedDict of
//! `torch._utils._rebuild_tensor_v2` tensors over Float/Double/Long/Int storages, read onto
//! the CPU whatever their saved location.
use crate::error::{bail_as, err_as, Context, Result};
use std::collections::HashMap;
use std::io::{Cursor, Read};
use std::path::Path;
use tch::{Kind, Tensor};
use zip::{CompressionMethod, ZipArchive};

/// Members of the zip container by name. PyTorch writes stored (uncompressed) entries only;
/// anything else is rejected so that what loads does not depend on which decompressors the
/// `zip` crate happens to be built with.
fn zip_entries(bytes: &[u8]) -> Result<HashMap<String, Vec<u8>>> {
    let mut archive =
        ZipArchive::new(Cursor::new(bytes)).context("zip: not a zip archive, or truncated")?;
    let mut out = HashMap::with_capacity(archive.len());
    for index in 0..archive.len() {
        let mut entry = archive
            .by_index(index)
            .with_context(|| format!("zip: unreadable entry #{index}"))?;
        let name = entry.name().to_owned();
        let method = entry.compression();
        if method != CompressionMethod::Stored {
            bail_as!(
                Import,
                "zip: entry {name} is compressed ({method}); only stored entries are supported"
            );
        }
        // A stored entry cannot outgrow the archive; a corrupt size field must not
        // turn into a huge allocation.
        let mut data = Vec::with_capacity(entry.size().min(bytes.len() as u64) as usize);
        entry
            .read_to_end(&mut data)
            .with_context(|| format!("zip: entry {name} truncated or corrupt"))?;
        out.insert(name, data);
    }
    Ok(out)
}

#[derive(Clone, Debug)]
enum Value {
    None,
    Bool(#[allow(dead_code)] bool),
    Int(i64),
    Float(#[allow(dead_code)] f64),
    Str(String),
    Tuple(Vec<Value>),
    List(Vec<Value>),
    Dict(Vec<(Value, Value)>),
    Global(String, String),
    Mark,
    Storage {
        kind: Kind,
        key: String,
    },
    Tensor {
        storage: Box<Value>,
        offset: i64,
        size: Vec<i64>,
        stride: Vec<i64>,
    },
    Opaque,
}

fn as_int_vec(v: &Value, what: &str) -> Result<Vec<i64>> {
    match v {
        Value::Tuple(xs) | Value::List(xs) => xs
            .iter()
            .map(|x| match x {
                Value::Int(i) => Ok(*i),
                _ => bail_as!(Import, "pickle: {what} holds a non-integer"),
            })
            .collect(),
        _ => bail_as!(Import, "pickle: {what} is not a tuple"),
    }
}

fn storage_kind(name: &str) -> Result<Kind> {
    Ok(match name {
        "FloatStorage" => Kind::Float,
        "DoubleStorage" => Kind::Double,
        "LongStorage" => Kind::Int64,
        "IntStorage" => Kind::Int,
        other => bail_as!(Import, "pickle: unsupported storage type torch.{other}"),
    })
}

/// Minimal pickle VM for state_dict pickles.
fn unpickle(data: &[u8]) -> Result<Value> {
    Unpickler {
        data,
        pos: 0,
        stack: Vec::new(),
        memo: HashMap::new(),
    }
    .run()
}

/// State of the pickle VM: the input and the read position, the stack and the memo.
struct Unpickler<'a> {
    data: &'a [u8],
    pos: usize,
    stack: Vec<Value>,
    memo: HashMap<u32, Value>,
}

impl<'a> Unpickler<'a> {
    /// Executes opcodes until STOP, whose popped value is the result.
    fn run(mut self) -> Result<Value> {
        loop {
            let op = self.take(1)?[0];
            if op == b'.' {
                return self.pop();
            }
            self.execute(op)?;
        }
    }

    /// One opcode other than STOP; `pos` is just past the opcode byte.
    fn execute(&mut self, op: u8) -> Result<()> {
        match op {
            // PROTO: the protocol byte is not checked.
            0x80 => {
                self.take(1)?;
            }
            b'c' => self.global()?,
            b'q' => {
                let k = self.take(1)?[0] as u32;
                self.memo_put(k, "BINPUT")?;
            }
            b'r' => {
                let k = self.take_u32()?;
                self.memo_put(k, "LONG_BINPUT")?;
            }
            b'h' => {
                let k = self.take(1)?[0] as u32;
                self.memo_get(k)?;
            }
            b'j' => {
                let k = self.take_u32()?;
                self.memo_get(k)?;
            }
            b'(' => self.stack.push(Value::Mark),
            b')' => self.stack.push(Value::Tuple(vec![])),
            b']' => self.stack.push(Value::List(vec![])),
            b'}' => self.stack.push(Value::Dict(vec![])),
            b'N' => self.stack.push(Value::None),
            0x88 => self.stack.push(Value::Bool(true)),
            0x89 => self.stack.push(Value::Bool(false)),
            b'K' => self.binint1()?,
            b'M' => self.binint2()?,
            b'J' => self.binint()?,
            0x8a => self.long1()?,
            b'G' => self.binfloat()?,
            b'X' => self.binunicode()?,
            b't' => {
                let items = self.pop_mark()?;
                self.stack.push(Value::Tuple(items));
            }
            0x85..=0x87 => self.tuple_n((op - 0x84) as usize)?,
            b'a' => self.append()?,
            b'e' => self.appends()?,
            b's' => self.setitem()?,
            b'u' => self.setitems()?,
            b'b' => {
                // BUILD sets attributes (OrderedDict `_metadata`); not needed for the weights.
                self.pop()?;
            }
            b'Q' => self.persistent_load()?,
            b'R' => self.reduce()?,
            other => bail_as!(
                Import,
                "pickle: unsupported opcode 0x{other:02x} at byte {}",
                self.pos - 1
            ),
        }
        Ok(())
    }

    // --- Input ---

    /// The next `n` bytes.
    fn take(&mut self, n: usize) -> Result<&'a [u8]> {
        let s = self
            .data
            .get(self.pos..self.pos + n)
            .ok_or_else(|| err_as!(Import, "pickle: truncated at byte {}", self.pos))?;
        self.pos += n;
        Ok(s)
    }

    fn take_u32(&mut self) -> Result<u32> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    /// A newline-terminated operand (GLOBAL's module and name), newline consumed.
    fn line(&mut self) -> Result<String> {
        let end = self.data[self.pos..]
            .iter()
            .position(|&b| b == b'\n')
            .ok_or_else(|| err_as!(Import, "pickle: bad GLOBAL"))?;
        let s = String::from_utf8_lossy(&self.data[self.pos..self.pos + end]).into_owned();
        self.pos += end + 1;
        Ok(s)
    }

    // --- Stack and memo ---

    fn pop(&mut self) -> Result<Value> {
        self.stack
            .pop()
            .ok_or_else(|| err_as!(Import, "pickle: stack underflow"))
    }

    /// The items above the topmost MARK, the MARK removed.
    fn pop_mark(&mut self) -> Result<Vec<Value>> {
        let m = self
            .stack
            .iter()
            .rposition(|v| matches!(v, Value::Mark))
            .ok_or_else(|| err_as!(Import, "pickle: missing MARK"))?;
        let items = self.stack.split_off(m + 1);
        self.stack.pop();
        Ok(items)
    }

    /// BINPUT / LONG_BINPUT: memoises the top of the stack, leaving it there.
    fn memo_put(&mut self, k: u32, opname: &str) -> Result<()> {
        let top = self
            .stack
            .last()
            .cloned()
            .ok_or_else(|| err_as!(Import, "pickle: {opname} on empty stack"))?;
        self.memo.insert(k, top);
        Ok(())
    }

    /// BINGET / LONG_BINGET.
    fn memo_get(&mut self, k: u32) -> Result<()> {
        let v = self
            .memo
            .get(&k)
            .cloned()
            .ok_or_else(|| err_as!(Import, "pickle: memo {k} unset"))?;
        self.stack.push(v);
        Ok(())
    }

    // --- Scalars ---

    fn binint1(&mut self) -> Result<()> {
        let v = self.take(1)?[0] as i64;
        self.stack.push(Value::Int(v));
        Ok(())
    }

    fn binint2(&mut self) -> Result<()> {
        let b = self.take(2)?;
        self.stack
            .push(Value::Int(u16::from_le_bytes([b[0], b[1]]) as i64));
        Ok(())
    }

    fn binint(&mut self) -> Result<()> {
        let b = self.take(4)?;
        self.stack.push(Value::Int(
            i32::from_le_bytes([b[0], b[1], b[2], b[3]]) as i64
        ));
        Ok(())
    }

    /// LONG1: a little-endian two's-complement integer of up to 8 bytes.
    fn long1(&mut self) -> Result<()> {
        let n = self.take(1)?[0] as usize;
        let b = self.take(n)?;
        if n > 8 {
            bail_as!(Import, "pickle: LONG1 of {n} bytes unsupported");
        }
        let mut v: i64 = 0;
        for (i, &x) in b.iter().enumerate() {
            v |= (x as i64) << (8 * i);
        }
        if n > 0 && n < 8 && b[n - 1] & 0x80 != 0 {
            v -= 1i64 << (8 * n);
        }
        self.stack.push(Value::Int(v));
        Ok(())
    }

    fn binfloat(&mut self) -> Result<()> {
        let b = self.take(8)?;
        self.stack.push(Value::Float(f64::from_be_bytes(
            b.try_into().expect("8 bytes"),
        )));
        Ok(())
    }

    fn binunicode(&mut self) -> Result<()> {
        let n = self.take_u32()? as usize;
        let s = String::from_utf8_lossy(self.take(n)?).into_owned();
        self.stack.push(Value::Str(s));
        Ok(())
    }

    // --- Containers ---

    /// TUPLE1..TUPLE3: the top `n` items become one tuple.
    fn tuple_n(&mut self, n: usize) -> Result<()> {
        if self.stack.len() < n {
            bail_as!(Import, "pickle: stack underflow in TUPLE{n}");
        }
        let items = self.stack.split_off(self.stack.len() - n);
        self.stack.push(Value::Tuple(items));
        Ok(())
    }

    fn append(&mut self) -> Result<()> {
        let v = self.pop()?;
        self.extend_top_list(vec![v], "APPEND")
    }

    fn appends(&mut self) -> Result<()> {
        let items = self.pop_mark()?;
        self.extend_top_list(items, "APPENDS")
    }

    /// `items` appended to the list on top of the stack (`op` names the opcode in the error).
    fn extend_top_list(&mut self, items: Vec<Value>, op: &str) -> Result<()> {
        match self.stack.last_mut() {
            Some(Value::List(l)) => l.extend(items),
            _ => bail_as!(Import, "pickle: {op} to non-list"),
        }
        Ok(())
    }

    fn setitem(&mut self) -> Result<()> {
        let v = self.pop()?;
        let k = self.pop()?;
        match self.stack.last_mut() {
            Some(Value::Dict(d)) => d.push((k, v)),
            _ => bail_as!(Import, "pickle: SETITEM on non-dict"),
        }
        Ok(())
    }

    fn setitems(&mut self) -> Result<()> {
        let items = self.pop_mark()?;
        if items.len() % 2 != 0 {
            bail_as!(Import, "pickle: SETITEMS with odd item count");
        }
        let Some(Value::Dict(d)) = self.stack.last_mut() else {
            bail_as!(Import, "pickle: SETITEMS on non-dict")
        };
        let mut it = items.into_iter();
        while let (Some(k), Some(v)) = (it.next(), it.next()) {
            d.push((k, v));
        }
        Ok(())
    }

    // --- Objects ---

    /// GLOBAL: `module\nname\n`.
    fn global(&mut self) -> Result<()> {
        let module = self.line()?;
        let name = self.line()?;
        self.stack.push(Value::Global(module, name));
        Ok(())
    }

    /// BINPERSID: a `("storage", torch.<Type>Storage, key, …)` id becomes a storage reference.
    fn persistent_load(&mut self) -> Result<()> {
        let pid = self.pop()?;
        let Value::Tuple(t) = pid else {
            bail_as!(Import, "pickle: persistent id is not a tuple")
        };
        match t.as_slice() {
            [Value::Str(tag), Value::Global(_, ty), Value::Str(key), ..] if tag == "storage" => {
                self.stack.push(Value::Storage {
                    kind: storage_kind(ty)?,
                    key: key.clone(),
                });
            }
            _ => bail_as!(Import, "pickle: unsupported persistent id"),
        }
        Ok(())
    }

    /// REDUCE: only OrderedDict and `_rebuild_tensor_v2` calls are understood; any other call
    /// yields an opaque value.
    fn reduce(&mut self) -> Result<()> {
        let args = self.pop()?;
        let f = self.pop()?;
        let Value::Tuple(args) = args else {
            bail_as!(Import, "pickle: REDUCE args are not a tuple")
        };
        let v = match &f {
            Value::Global(m, n) if m == "collections" && n == "OrderedDict" => Value::Dict(vec![]),
            Value::Global(m, n) if m == "torch._utils" && n == "_rebuild_tensor_v2" => {
                rebuild_tensor(&args)?
            }
            _ => Value::Opaque,
        };
        self.stack.push(v);
        Ok(())
    }
}

/// `_rebuild_tensor_v2(storage, offset, size, stride, …)`; the trailing arguments
/// (requires_grad, backward hooks) do not matter for weights.
fn rebuild_tensor(args: &[Value]) -> Result<Value> {
    if args.len() < 4 {
        bail_as!(
            Import,
            "pickle: _rebuild_tensor_v2 with {} args",
            args.len()
        );
    }
    let Value::Int(offset) = args[1] else {
        bail_as!(Import, "pickle: tensor offset is not an int")
    };
    Ok(Value::Tensor {
        storage: Box::new(args[0].clone()),
        offset,
        size: as_int_vec(&args[2], "tensor size")?,
        stride: as_int_vec(&args[3], "tensor stride")?,
    })
}

/// Named CPU tensors of a `torch.save`d state_dict, in file order.
pub fn read_state_dict(path: &Path) -> Result<Vec<(String, Tensor)>> {
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    read_state_dict_bytes(&bytes)
        .with_context(|| format!("parsing PyTorch state_dict {}", path.display()))
}

pub fn read_state_dict_bytes(bytes: &[u8]) -> Result<Vec<(String, Tensor)>> {
    let entries = zip_entries(bytes)?;
    let pkl_name = entries
        .keys()
        .find(|k| k.ends_with("/data.pkl") || k.as_str() == "data.pkl")
        .ok_or_else(|| err_as!(Import, "no data.pkl in archive"))?
        .clone();
    let prefix = &pkl_name[..pkl_name.len() - "data.pkl".len()];
    let Value::Dict(items) = unpickle(&entries[&pkl_name])? else {
        bail_as!(Import, "data.pkl is not a dict (not a state_dict)")
    };
    let mut out = Vec::with_capacity(items.len());
    for (k, v) in items {
        let Value::Str(name) = k else {
            bail_as!(Import, "state_dict key is not a string")
        };
        let Value::Tensor {
            storage,
            offset,
            size,
            stride,
        } = v
        else {
            bail_as!(Import, "state_dict entry {name} is not a tensor")
        };
        let Value::Storage { kind, key } = *storage else {
            bail_as!(Import, "{name}: tensor without storage")
        };
        let raw = entries
            .get(&format!("{prefix}data/{key}"))
            .ok_or_else(|| err_as!(Import, "{name}: storage data/{key} missing from archive"))?;
        let elem = kind.elt_size_in_bytes();
        if raw.len() % elem != 0 {
            bail_as!(
                Import,
                "{name}: storage size {} is not a multiple of {elem}",
                raw.len()
            );
        }
        let numel = (raw.len() / elem) as i64;
        if size.len() != stride.len() || size.iter().chain(&stride).any(|&x| x < 0) || offset < 0 {
            bail_as!(
                Import,
                "{name}: invalid size {size:?} / stride {stride:?} / offset {offset}"
            );
        }
        let last = offset
            + size
                .iter()
                .zip(&stride)
                .map(|(s, st)| (s - 1).max(0) * st)
                .sum::<i64>();
        if size.iter().all(|&s| s > 0) && last >= numel {
            bail_as!(
                Import,
                "{name}: view {size:?}/{stride:?}+{offset} exceeds storage of {numel} elements"
            );
        }
        let flat = Tensor::f_from_data_size(raw, &[numel], kind)?;
        let t = flat
            .f_as_strided(&size, &stride, Some(offset))?
            .contiguous();
        out.push((name, t));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::read_state_dict_bytes;
    use std::io::{Cursor, Write};
    use zip::write::{FileOptions, ZipWriter};
    use zip::CompressionMethod;

    /// A `torch.save`-shaped archive (stored entries) whose pickle is an empty dict.
    fn empty_state_dict_zip() -> Vec<u8> {
        let mut writer = ZipWriter::new(Cursor::new(Vec::new()));
        let stored = FileOptions::default().compression_method(CompressionMethod::Stored);
        writer.start_file("archive/data.pkl", stored).unwrap();
        writer.write_all(b"\x80\x02}q\x00.").unwrap();
        writer.finish().unwrap().into_inner()
    }

    #[test]
    fn empty_state_dict_reads() {
        assert!(read_state_dict_bytes(&empty_state_dict_zip())
            .unwrap()
            .is_empty());
    }

    #[test]
    fn compressed_entry_is_rejected() {
        let mut bytes = empty_state_dict_zip();
        // Mark the entry deflated in its local header (method at +8) and in the
        // central directory (method at +10).
        let local = 0;
        let central = bytes.windows(4).position(|w| w == b"PK\x01\x02").unwrap();
        bytes[local + 8] = 8;
        bytes[central + 10] = 8;
        let e = format!("{:#}", read_state_dict_bytes(&bytes).unwrap_err());
        assert!(e.contains("archive/data.pkl is compressed"), "{e}");
    }

    #[test]
    fn non_zip_and_truncated_zip_are_rejected() {
        let e = format!("{:#}", read_state_dict_bytes(b"not a zip").unwrap_err());
        assert!(e.contains("not a zip archive"), "{e}");
        let bytes = empty_state_dict_zip();
        let e = format!(
            "{:#}",
            read_state_dict_bytes(&bytes[..bytes.len() - 10]).unwrap_err()
        );
        assert!(e.contains("not a zip archive"), "{e}");
    }
}
