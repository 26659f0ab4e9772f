//! Our own chunk decoder for the filter pipeline SWIFT writes and `hdf5-pure` 0.47.0 cannot undo.
//!
//! SWIFT puts Fletcher-32 *first* in its pipelines (fletcher32, shuffle, deflate: see the `Cells`
//! datasets of the fixture, and every particle dataset when its compression is on). The bytes
//! that reach the shuffle filter are then N · size + 4 long; libhdf5's shuffle leaves the
//! remainder bytes in place at the end, `hdf5-pure` refuses them ("shuffle: data length not a
//! multiple of element size"). For such datasets (Fletcher-32 before shuffle) we read the chunks'
//! stored bytes through `hdf5-pure`'s chunk index and undo deflate, shuffle and Fletcher-32
//! ourselves, the way libhdf5 does. Other pipelines are left to `hdf5-pure`.

use std::io::Read;

use hdf5_pure::{Dataset, Datatype, DatatypeByteOrder, File};

/// HDF5 filter ids.
const DEFLATE: u16 = 1;
const SHUFFLE: u16 = 2;
const FLETCHER32: u16 = 3;

type Res<T> = std::result::Result<T, String>;

/// Whether the dataset's pipeline has Fletcher-32 before shuffle (SWIFT's order).
pub(crate) fn needs_own_decoder(ds: &Dataset) -> bool {
    let ids = ds.filters();
    let at = |id| ids.iter().position(|&i| i == id);
    matches!((at(FLETCHER32), at(SHUFFLE)), (Some(f), Some(s)) if f < s)
}

#[derive(Clone, Copy)]
enum Kind {
    Float,
    Signed,
    Unsigned,
}

#[derive(Clone, Copy)]
struct Element {
    kind: Kind,
    size: usize,
    big_endian: bool,
}

fn element(ds: &Dataset) -> Res<Element> {
    let order = |o: &DatatypeByteOrder| match o {
        DatatypeByteOrder::LittleEndian => Ok(false),
        DatatypeByteOrder::BigEndian => Ok(true),
        _ => Err("unsupported byte order".to_string()),
    };
    let (kind, size, big_endian) = match ds.datatype().map_err(|e| e.to_string())? {
        Datatype::FloatingPoint { size: size @ (4 | 8), byte_order, .. } => (Kind::Float, size, order(&byte_order)?),
        Datatype::FixedPoint { size: size @ (1 | 2 | 4 | 8), byte_order, layout } => {
            (if layout.signed { Kind::Signed } else { Kind::Unsigned }, size, order(&byte_order)?)
        }
        other => return Err(format!("unsupported datatype {other:?} in a Fletcher-32-first pipeline")),
    };
    Ok(Element { kind, size: size as usize, big_endian })
}

/// Reads the dataset as f64 values.
pub(crate) fn read_f64(file: &File, ds: &Dataset) -> Res<Vec<f64>> {
    let (e, raw) = read_raw(file, ds)?;
    Ok(raw.chunks_exact(e.size).map(|b| decode(e, b).0).collect())
}

/// Reads the dataset as u64 values (negative integers and non-integral floats are errors).
pub(crate) fn read_u64(file: &File, ds: &Dataset) -> Res<Vec<u64>> {
    let (e, raw) = read_raw(file, ds)?;
    raw.chunks_exact(e.size)
        .map(|b| match decode(e, b) {
            (_, Some(u)) => Ok(u),
            (x, None) => Err(format!("{x} is not an unsigned integer")),
        })
        .collect()
}

/// One element as f64, and as u64 when it is a non-negative integer.
fn decode(e: Element, bytes: &[u8]) -> (f64, Option<u64>) {
    let mut b = [0u8; 8];
    if e.big_endian {
        for (dst, src) in b.iter_mut().zip(bytes.iter().rev()) {
            *dst = *src;
        }
    } else {
        b[..e.size].copy_from_slice(bytes);
    }
    let bits = u64::from_le_bytes(b);
    let shift = 64 - 8 * e.size as u32;
    match e.kind {
        Kind::Float if e.size == 4 => (f64::from(f32::from_bits(bits as u32)), None),
        Kind::Float => (f64::from_bits(bits), None),
        Kind::Unsigned => (bits as f64, Some(bits)),
        Kind::Signed => {
            let i = ((bits << shift) as i64) >> shift;
            (i as f64, u64::try_from(i).ok())
        }
    }
}

/// The dataset's elements as raw bytes in row-major order, in the file's byte order.
fn read_raw(file: &File, ds: &Dataset) -> Res<(Element, Vec<u8>)> {
    let e = element(ds)?;
    let err = |x: hdf5_pure::Error| x.to_string();
    let shape = ds.shape().map_err(err)?;
    let chunk = ds.chunk_shape().map_err(err)?.ok_or("a filtered dataset that is not chunked")?;
    if !(1..=2).contains(&shape.len()) || chunk.len() != shape.len() || chunk.contains(&0) {
        return Err(format!("unsupported shape {shape:?} with chunks {chunk:?}"));
    }
    let size = e.size as u64;
    let total = shape.iter().try_fold(size, |a, &b| a.checked_mul(b)).ok_or("dataset too large")?;
    let chunk_bytes = chunk.iter().try_fold(size, |a, &b| a.checked_mul(b)).ok_or("chunk too large")?;
    let total = usize::try_from(total).map_err(|_| "dataset too large")?;
    let chunk_bytes = usize::try_from(chunk_bytes).map_err(|_| "chunk too large")?;
    let mut out = Vec::new();
    out.try_reserve_exact(total).map_err(|_| format!("cannot allocate {total} bytes"))?;
    out.resize(total, 0u8);
    let pipeline = ds.filter_pipeline();
    let bytes = file.as_bytes();
    for c in ds.chunks().map_err(err)? {
        let start = usize::try_from(c.address).map_err(|_| "chunk address out of range")?;
        let len = usize::try_from(c.storage_size).map_err(|_| "chunk size out of range")?;
        let stored =
            start.checked_add(len).and_then(|end| bytes.get(start..end)).ok_or("chunk beyond the end of the file")?;
        let mut data = stored.to_vec();
        for (i, filter) in pipeline.iter().enumerate().rev() {
            if i < 32 && c.filter_mask & (1 << i) != 0 {
                continue;
            }
            data = match filter.id {
                DEFLATE => inflate(&data, chunk_bytes + 4)?,
                SHUFFLE => unshuffle(&data, filter.client_data.first().map_or(e.size, |&s| s as usize)),
                FLETCHER32 => strip_fletcher32(&data)?,
                id => return Err(format!("filter {id} is not supported in a Fletcher-32-first pipeline")),
            };
        }
        if data.len() != chunk_bytes {
            return Err(format!("a chunk decoded to {} bytes instead of {chunk_bytes}", data.len()));
        }
        place(&mut out, &data, &shape, &chunk, &c.offset, e.size)?;
    }
    Ok((e, out))
}

/// Copies one decoded chunk (offset `offset`, shape `chunk`) into the row-major `out`.
fn place(out: &mut [u8], data: &[u8], shape: &[u64], chunk: &[u64], offset: &[u64], size: usize) -> Res<()> {
    if offset.len() != shape.len() || offset.iter().zip(shape).any(|(o, s)| o >= s) {
        return Err(format!("chunk offset {offset:?} outside the dataset's shape {shape:?}"));
    }
    // Rank 1 is rank 2 with one column.
    let (s0, s1, c0, c1, o0, o1) = match (shape, chunk, offset) {
        ([s0], [c0], [o0]) => (*s0, 1, *c0, 1, *o0, 0),
        ([s0, s1], [c0, c1], [o0, o1]) => (*s0, *s1, *c0, *c1, *o0, *o1),
        _ => return Err("unsupported rank".into()),
    };
    let (rows, cols) = (c0.min(s0 - o0) as usize, c1.min(s1 - o1) as usize);
    for r in 0..rows {
        let src = r * c1 as usize * size;
        let dst = ((o0 as usize + r) * s1 as usize + o1 as usize) * size;
        out[dst..dst + cols * size].copy_from_slice(&data[src..src + cols * size]);
    }
    Ok(())
}

/// zlib-inflates `data`, refusing output longer than `limit` bytes.
fn inflate(data: &[u8], limit: usize) -> Res<Vec<u8>> {
    let mut out = Vec::new();
    flate2::read::ZlibDecoder::new(data)
        .take(limit as u64 + 1)
        .read_to_end(&mut out)
        .map_err(|e| format!("deflate: {e}"))?;
    if out.len() > limit {
        return Err("deflate: a chunk inflates past its size".into());
    }
    Ok(out)
}

/// libhdf5's unshuffle: byte planes of `size`-byte elements; remainder bytes stay at the end.
fn unshuffle(data: &[u8], size: usize) -> Vec<u8> {
    let n = data.len() / size.max(1);
    if size <= 1 || n <= 1 {
        return data.to_vec();
    }
    let mut out = data.to_vec();
    for i in 0..n {
        for j in 0..size {
            out[i * size + j] = data[j * n + i];
        }
    }
    out
}

/// Checks and strips the trailing Fletcher-32 checksum (stored little-endian). Like libhdf5, the
/// byte-swapped form that old library versions wrote is accepted too.
fn strip_fletcher32(data: &[u8]) -> Res<Vec<u8>> {
    let Some(split) = data.len().checked_sub(4) else {
        return Err("fletcher32: chunk shorter than its checksum".into());
    };
    let (payload, tail) = data.split_at(split);
    let stored = u32::from_le_bytes([tail[0], tail[1], tail[2], tail[3]]);
    let sum = fletcher32(payload);
    // libhdf5 also accepts the checksum with the bytes of each 16-bit half swapped.
    let reversed = ((sum & 0x00ff_00ff) << 8) | ((sum >> 8) & 0x00ff_00ff);
    if stored != sum && stored != reversed {
        return Err(format!("fletcher32: checksum mismatch (stored {stored:#010x}, computed {sum:#010x})"));
    }
    Ok(payload.to_vec())
}

/// HDF5's Fletcher-32 (`H5_checksum_fletcher32`): big-endian 16-bit words, sums folded every
/// 360 words.
fn fletcher32(data: &[u8]) -> u32 {
    let (mut sum1, mut sum2) = (0u32, 0u32);
    let words = data.chunks_exact(2);
    let odd = words.remainder().first().copied();
    let mut k = 0;
    for w in words {
        sum1 += u32::from(w[0]) << 8 | u32::from(w[1]);
        sum2 += sum1;
        k += 1;
        if k == 360 {
            sum1 = (sum1 & 0xffff) + (sum1 >> 16);
            sum2 = (sum2 & 0xffff) + (sum2 >> 16);
            k = 0;
        }
    }
    if k > 0 {
        sum1 = (sum1 & 0xffff) + (sum1 >> 16);
        sum2 = (sum2 & 0xffff) + (sum2 >> 16);
    }
    if let Some(b) = odd {
        sum1 += u32::from(b) << 8;
        sum2 += sum1;
        sum1 = (sum1 & 0xffff) + (sum1 >> 16);
        sum2 = (sum2 & 0xffff) + (sum2 >> 16);
    }
    sum1 = (sum1 & 0xffff) + (sum1 >> 16);
    sum2 = (sum2 & 0xffff) + (sum2 >> 16);
    (sum2 << 16) | sum1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixture() -> File {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/sod1d_sphenix_cubic-spline.hdf5");
        File::open(path).expect("the SWIFT fixture opens")
    }

    #[test]
    fn swift_cell_counts_decode_and_add_up_to_the_particles() {
        let file = fixture();
        let ds = file.dataset("Cells/Counts/PartType0").unwrap();
        assert!(needs_own_decoder(&ds), "SWIFT's pipeline is fletcher32, shuffle, deflate");
        let counts = read_u64(&file, &ds).unwrap();
        assert_eq!(counts.len(), 1728);
        assert_eq!(counts.iter().sum::<u64>(), 900);
        let offsets = read_u64(&file, &file.dataset("Cells/OffsetsInFile/PartType0").unwrap()).unwrap();
        assert_eq!(offsets[0], 0);
        assert!(offsets.windows(2).zip(&counts).all(|(w, &c)| w[1] == w[0] + c));
    }

    #[test]
    fn swift_cell_centres_decode_as_rows_across_a_partial_chunk() {
        let file = fixture();
        let ds = file.dataset("Cells/Centres").unwrap();
        let centres = read_f64(&file, &ds).unwrap();
        assert_eq!(centres.len(), 1728 * 3);
        // The cells tile the box [0, 2]: every centre is inside it.
        assert!(centres.iter().all(|&c| c > 0.0 && c < 2.0), "{:?}", &centres[..9]);
        let files = read_f64(&file, &file.dataset("Cells/Files/PartType0").unwrap()).unwrap();
        assert!(files.iter().all(|&f| f == 0.0));
    }

    #[test]
    fn unshuffle_keeps_the_remainder_in_place() {
        // Two 4-byte elements shuffled (planes 0..4), then 4 checksum bytes left alone.
        let data = [1, 5, 2, 6, 3, 7, 4, 8, 9, 9, 9, 9];
        assert_eq!(unshuffle(&data[..8], 4), [1, 2, 3, 4, 5, 6, 7, 8]);
        let mut padded = data.to_vec();
        padded.truncate(10);
        assert_eq!(unshuffle(&padded, 4).len(), 10);
    }

    #[test]
    fn fletcher32_mismatch_is_an_error() {
        let mut data = b"abcdefgh".to_vec();
        data.extend_from_slice(&fletcher32(b"abcdefgh").to_le_bytes());
        assert_eq!(strip_fletcher32(&data).unwrap(), b"abcdefgh");
        data[0] ^= 1;
        assert!(strip_fletcher32(&data).is_err());
        assert!(strip_fletcher32(&[1, 2]).is_err());
    }
}
