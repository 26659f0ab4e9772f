//! `Snapshot::from_bytes` on random, truncated and mutated inputs returns, never panics.

mod snapshot_support;

use gdisph_snapshot::{Format, Snapshot, SnapshotError, WriteOptions};

/// xorshift64*: a small deterministic generator, so that a failure reproduces.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| self.next() as u8).collect()
    }
}

/// Parses every input; counts the library panics that were caught (reported, not failed: the
/// contract is "no panic reaches the caller").
fn run(inputs: impl IntoIterator<Item = Vec<u8>>) -> (usize, usize) {
    let (mut count, mut panics) = (0, 0);
    for input in inputs {
        count += 1;
        if let Err(SnapshotError::Panic { message, .. }) = Snapshot::from_bytes(&input) {
            eprintln!("caught a panic of the HDF5 reader: {message}");
            panics += 1;
        }
    }
    (count, panics)
}

fn seeds() -> Vec<Vec<u8>> {
    let ours = snapshot_support::sample(3, 64);
    let compressed = WriteOptions { deflate: Some(4), ..Default::default() };
    vec![
        ours.to_hdf5_bytes(&WriteOptions::default()).unwrap(),
        ours.to_hdf5_bytes(&compressed).unwrap(),
        std::fs::read(snapshot_support::fixture()).unwrap(),
        ours.to_csv_string().unwrap().into_bytes(),
    ]
}

#[test]
fn random_bytes_are_errors() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut inputs = Vec::new();
    for k in 0..300 {
        let len = rng.below(4096);
        let mut b = rng.bytes(len);
        if k % 2 == 0 {
            // Behind the HDF5 signature, so that the HDF5 parser sees them.
            let mut signed = Format::HDF5_SIGNATURE.to_vec();
            signed.append(&mut b);
            b = signed;
        }
        inputs.push(b);
    }
    inputs.push(Vec::new());
    inputs.push(Format::HDF5_SIGNATURE.to_vec());
    for input in &inputs {
        assert!(Snapshot::from_bytes(input).is_err(), "{} random bytes parsed as a snapshot", input.len());
    }
    let (n, panics) = run(inputs);
    eprintln!("{n} random inputs, {panics} caught panics");
}

#[test]
fn truncated_files_never_panic() {
    let mut rng = Rng(42);
    let mut inputs = Vec::new();
    for seed in seeds() {
        for _ in 0..100 {
            inputs.push(seed[..rng.below(seed.len())].to_vec());
        }
    }
    let (n, panics) = run(inputs);
    eprintln!("{n} truncated inputs, {panics} caught panics");
}

#[test]
fn mutated_files_never_panic() {
    let mut rng = Rng(7);
    let mut inputs = Vec::new();
    for seed in seeds() {
        for _ in 0..100 {
            let mut b = seed.clone();
            for _ in 0..1 + rng.below(8) {
                let at = rng.below(b.len());
                match rng.below(3) {
                    0 => b[at] ^= 1 << rng.below(8),
                    1 => b[at] = rng.next() as u8,
                    _ => b[at] = 0xff,
                }
            }
            inputs.push(b);
        }
    }
    let (n, panics) = run(inputs);
    eprintln!("{n} mutated inputs, {panics} caught panics");
}
