//! GIF's variable-length LZW, specialised for animation frames.
//!
//! Frames after the first are mostly the transparent index (pixels unchanged from the
//! previous frame) in long runs. A general encoder such as weezl, which the gif crate uses,
//! walks its dictionary once per byte and was 40 % of the time of a whole render. This one
//! produces the textbook greedy codes (tests compare it with a plain transcription and
//! decode it with weezl's decoder) but keeps the codes of runs of the transparent index in a
//! table by run length, so a run advances by whole known runs at a time; other strings use
//! an open-addressing hash of (prefix, byte). (weezl's output differs slightly: its tree
//! sometimes emits a shorter string than the longest known; both decode the same.)

use crate::deadline::{Cancel, Cancelled};

/// Bits of the literal alphabet: 8, so codes start at 9 bits.
const MIN_CODE_SIZE: u8 = 8;
const CLEAR: u16 = 1 << MIN_CODE_SIZE;
const END: u16 = CLEAR + 1;
const FIRST_FREE: u16 = CLEAR + 2;
/// GIF codes are at most 12 bits.
const MAX_CODES: u16 = 4096;
/// Slots of the hash table (a power of two well above 4096 entries).
const HASH_SLOTS: usize = 1 << 13;
const EMPTY: u32 = u32::MAX;

/// Compresses `data` (bytes < 256) into a GIF image data block body: the minimum code size
/// byte, then the LZW codes packed least significant bit first. `Err(Cancelled)` once
/// `cancel` says so (read every 2¹⁸ steps of the encoder).
pub fn encode(data: &[u8], run_byte: u8, cancel: Cancel) -> Result<Vec<u8>, Cancelled> {
    let mut encoder = Encoder::new(run_byte);
    encoder.encode(data, cancel)?;
    Ok(encoder.out)
}

struct Encoder {
    out: Vec<u8>,
    bit_buffer: u64,
    bit_count: u32,
    code_size: u32,
    next_code: u16,
    /// Keys (prefix << 8 | byte) and codes of the strings that are not runs of `run_byte`.
    keys: Box<[u32; HASH_SLOTS]>,
    codes: Box<[u16; HASH_SLOTS]>,
    run_byte: u8,
    /// `run_codes[n]`: the code of `run_byte` repeated n + 1 times (entry 0 is the literal).
    run_codes: Vec<u16>,
}

impl Encoder {
    fn new(run_byte: u8) -> Self {
        Self {
            out: vec![MIN_CODE_SIZE],
            bit_buffer: 0,
            bit_count: 0,
            code_size: u32::from(MIN_CODE_SIZE) + 1,
            next_code: FIRST_FREE,
            keys: Box::new([EMPTY; HASH_SLOTS]),
            codes: Box::new([0; HASH_SLOTS]),
            run_byte,
            run_codes: vec![u16::from(run_byte)],
        }
    }

    fn emit(&mut self, code: u16) {
        self.bit_buffer |= u64::from(code) << self.bit_count;
        self.bit_count += self.code_size;
        while self.bit_count >= 8 {
            self.out.push(self.bit_buffer as u8);
            self.bit_buffer >>= 8;
            self.bit_count -= 8;
        }
    }

    fn reset(&mut self) {
        self.keys.fill(EMPTY);
        self.run_codes.truncate(1);
        self.next_code = FIRST_FREE;
        self.code_size = u32::from(MIN_CODE_SIZE) + 1;
    }

    #[inline]
    fn slot(key: u32) -> usize {
        (key.wrapping_mul(0x9E37_79B1) >> (32 - 13)) as usize
    }

    fn find(&self, key: u32) -> Result<u16, usize> {
        let mut slot = Self::slot(key);
        loop {
            match self.keys[slot] {
                EMPTY => return Err(slot),
                k if k == key => return Ok(self.codes[slot]),
                _ => slot = (slot + 1) & (HASH_SLOTS - 1),
            }
        }
    }

    /// Adds the string `prefix`+`byte` as the next code, or clears a full table. `slot` is
    /// where a hashed entry goes; `None` for the next run of `run_byte`.
    fn add(&mut self, slot: Option<usize>, key: u32) {
        if self.next_code == MAX_CODES {
            // Same policy as weezl: clear when the 12-bit table is full.
            self.emit(CLEAR);
            self.reset();
            return;
        }
        match slot {
            Some(slot) => {
                self.keys[slot] = key;
                self.codes[slot] = self.next_code;
            }
            None => self.run_codes.push(self.next_code),
        }
        if u32::from(self.next_code) == (1 << self.code_size) && self.code_size < 12 {
            self.code_size += 1;
        }
        self.next_code += 1;
    }

    /// Encodes all of `data`, unless `cancel` says stop first.
    fn encode(&mut self, data: &[u8], cancel: Cancel) -> Result<(), Cancelled> {
        self.emit(CLEAR);
        let Some((&first, mut rest)) = data.split_first() else {
            self.emit(END);
            self.flush();
            return Ok(());
        };
        let mut steps = 0u32;
        let mut prefix = u16::from(first);
        // Length − 1 of the run of `run_byte` that `prefix` stands for, when it is one.
        let mut run: Option<usize> = (first == self.run_byte).then_some(0);
        while let Some((&byte, tail)) = rest.split_first() {
            steps = steps.wrapping_add(1);
            if steps & 0x3_FFFF == 0 {
                cancel.check()?;
            }
            if let Some(length) = run.filter(|_| byte == self.run_byte) {
                // Jump over as much of the run as the table already has codes for.
                let known = self.run_codes.len() - 1 - length;
                let available = rest
                    .iter()
                    .take(known)
                    .take_while(|&&b| b == self.run_byte)
                    .count();
                if available > 0 {
                    let length = length + available;
                    prefix = self.run_codes[length];
                    run = Some(length);
                    rest = &rest[available..];
                    continue;
                }
                // The run is longer than any known: emit it and learn one longer.
                self.emit(prefix);
                self.add(None, 0);
                prefix = u16::from(byte);
                run = Some(0);
                rest = tail;
                continue;
            }
            let key = (u32::from(prefix) << 8) | u32::from(byte);
            match self.find(key) {
                Ok(code) => {
                    prefix = code;
                    run = None;
                }
                Err(slot) => {
                    self.emit(prefix);
                    self.add(Some(slot), key);
                    prefix = u16::from(byte);
                    run = (byte == self.run_byte).then_some(0);
                }
            }
            rest = tail;
        }
        self.emit(prefix);
        // The decoder adds one more entry on reading that last code; its code size may grow.
        if u32::from(self.next_code) > (1 << self.code_size) - 1 && self.code_size < 12 {
            self.code_size += 1;
        }
        self.emit(END);
        self.flush();
        Ok(())
    }

    fn flush(&mut self) {
        if self.bit_count > 0 {
            self.out.push(self.bit_buffer as u8);
            self.bit_buffer = 0;
            self.bit_count = 0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;
    use weezl::BitOrder;
    use weezl::decode::Decoder;

    /// Textbook greedy GIF LZW (a HashMap dictionary, one byte at a time), packed LSB first.
    fn reference(data: &[u8]) -> Vec<u8> {
        let mut codes: Vec<(u16, u32)> = vec![(CLEAR, 9)];
        let (mut dictionary, mut next, mut size) = (HashMap::new(), FIRST_FREE, 9u32);
        if let Some((&first, rest)) = data.split_first() {
            let mut prefix = u16::from(first);
            for &byte in rest {
                if let Some(&code) = dictionary.get(&(prefix, byte)) {
                    prefix = code;
                    continue;
                }
                codes.push((prefix, size));
                if next == MAX_CODES {
                    codes.push((CLEAR, size));
                    dictionary.clear();
                    next = FIRST_FREE;
                    size = 9;
                } else {
                    dictionary.insert((prefix, byte), next);
                    if u32::from(next) == 1 << size && size < 12 {
                        size += 1;
                    }
                    next += 1;
                }
                prefix = u16::from(byte);
            }
            codes.push((prefix, size));
            if u32::from(next) > (1 << size) - 1 && size < 12 {
                size += 1;
            }
        }
        codes.push((END, size));
        let mut out = vec![MIN_CODE_SIZE];
        let (mut buffer, mut bits) = (0u64, 0u32);
        for (code, size) in codes {
            buffer |= u64::from(code) << bits;
            bits += size;
            while bits >= 8 {
                out.push(buffer as u8);
                buffer >>= 8;
                bits -= 8;
            }
        }
        if bits > 0 {
            out.push(buffer as u8);
        }
        out
    }

    fn check(data: &[u8]) {
        let ours = encode(data, 0, Cancel::never()).unwrap();
        let expected = reference(data);
        let first_difference = ours.iter().zip(&expected).position(|(a, b)| a != b);
        assert!(
            ours.len() == expected.len() && first_difference.is_none(),
            "{} bytes: lengths {} vs {}, first difference at {first_difference:?}",
            data.len(),
            ours.len(),
            expected.len()
        );
        // And an independent decoder reads it back.
        let decoded = Decoder::new(BitOrder::Lsb, MIN_CODE_SIZE)
            .decode(&ours[1..])
            .unwrap();
        assert!(decoded == data, "round trip of {} bytes", data.len());
    }

    #[test]
    fn greedy_codes_that_decode_back() {
        check(&[]);
        check(&[0]);
        check(&[7]);
        check(&[0; 10]);
        check(&[0; 100_000]);
        check(&[3; 100_000]);
        let mut state = 1u32;
        let mut random = |modulus: u32| {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state % modulus
        };
        // Random bytes fill the table and force clears.
        let noise: Vec<u8> = (0..200_000).map(|_| random(256) as u8).collect();
        check(&noise);
        // Frame-like data: long transparent runs broken by short strokes.
        let mut frame = Vec::new();
        for _ in 0..3000 {
            frame.extend(std::iter::repeat_n(0u8, random(700) as usize));
            frame.extend((0..random(12)).map(|_| 1 + random(5) as u8));
        }
        check(&frame);
        let mixed: Vec<u8> = (0..300_000)
            .map(|i| {
                if (i / 37) % 5 == 0 {
                    random(3) as u8
                } else {
                    0
                }
            })
            .collect();
        check(&mixed);
        for length in [1, 2, 3, 4, 5, 100, 4000, 70_000] {
            check(&(0..length).map(|i| (i % 7 == 0) as u8).collect::<Vec<_>>());
        }
    }
}
