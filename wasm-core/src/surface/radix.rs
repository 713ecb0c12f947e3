//! LSD radix sort of items by a key: the weld's cell sort and the BVH's Morton
//! order in a few sequential passes instead of a comparison sort's random
//! accesses. Stable: equal keys keep their order.

use super::chunks::chunked;

const DIGIT: u32 = 11;
const BUCKETS: usize = 1 << DIGIT;

/// Sorts `pairs` by their keys, of which only the low `key_bits` bits may be set.
#[cfg(test)]
pub(crate) fn sort_by_key(pairs: &mut Vec<(u64, u32)>, key_bits: u32) {
    sort_by(pairs, |p| p.0, key_bits);
}

/// Sorts `pairs` by `key` of each, of which only the low `key_bits` bits may be set
/// (items as small as can be: each pass moves every one).
pub(crate) fn sort_by<T: Copy + Default>(
    pairs: &mut Vec<T>,
    key: impl Fn(T) -> u64,
    key_bits: u32,
) {
    let passes = key_bits.min(64).div_ceil(DIGIT) as usize;
    // Every digit's counts in one read of the pairs, not one read per pass.
    let mut counts = vec![[0usize; BUCKETS]; passes];
    chunked(pairs.len(), |range| {
        for &pair in pairs.get(range).unwrap_or_default() {
            let k = key(pair);
            for (pass, count) in counts.iter_mut().enumerate() {
                let digit = ((k >> (pass as u32 * DIGIT)) as usize) & (BUCKETS - 1);
                if let Some(c) = count.get_mut(digit) {
                    *c += 1;
                }
            }
        }
    });
    let mut scratch = vec![T::default(); pairs.len()];
    for (pass, starts) in counts.iter_mut().enumerate() {
        // A digit every key shares moves nothing: skip the pass.
        if starts.contains(&pairs.len()) {
            continue;
        }
        let shift = pass as u32 * DIGIT;
        let digit = |k: u64| ((k >> shift) as usize) & (BUCKETS - 1);
        let mut total = 0;
        for start in starts.iter_mut() {
            let count = *start;
            *start = total;
            total += count;
        }
        chunked(pairs.len(), |range| {
            for &pair in pairs.get(range).unwrap_or_default() {
                if let Some(at) = starts.get_mut(digit(key(pair))) {
                    if let Some(slot) = scratch.get_mut(*at) {
                        *slot = pair;
                    }
                    *at += 1;
                }
            }
        });
        std::mem::swap(pairs, &mut scratch);
    }
}

#[cfg(test)]
mod tests {
    use super::sort_by_key;

    #[test]
    fn sorts_like_a_stable_comparison_sort() {
        let mut numbers = crate::test_numbers::Lcg(5);
        let mut pairs: Vec<(u64, u32)> = (0..5000u32)
            .map(|i| ((numbers.bits() >> 20) % 977, i))
            .collect();
        let mut expected = pairs.clone();
        expected.sort_by_key(|p| p.0);
        sort_by_key(&mut pairs, 10);
        assert_eq!(pairs, expected);
    }
}
