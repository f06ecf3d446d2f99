//! The runs of a study over several keys (the cartesian product of their values) and how a
//! study is cut into shards.

/// The value indices, one per key, of run `run` of the cartesian product of keys with `lens`
/// values each: the first key outermost, the last changing fastest (`[2, 3]`: runs 0..6 are
/// `[0,0] [0,1] [0,2] [1,0] [1,1] [1,2]`).
pub fn point(run: usize, lens: &[usize]) -> Vec<usize> {
    let mut rest = run;
    let mut idx = vec![0; lens.len()];
    for (i, &n) in lens.iter().enumerate().rev() {
        idx[i] = rest % n.max(1);
        rest /= n.max(1);
    }
    idx
}

/// Whether run `run` (0-based) belongs to shard `shard` of `count` (1-based, `1..=count`): runs
/// are dealt round-robin (run k to shard k mod count + 1), so each run is in exactly one shard
/// for any count, and shards of a sweep whose cost grows along a key get alike shares of it.
pub fn in_shard(run: usize, shard: usize, count: usize) -> bool {
    count > 0 && run % count + 1 == shard
}

/// The runs of shard `shard` of `count` among `runs`, in order.
pub fn shard_runs(runs: usize, shard: usize, count: usize) -> Vec<usize> {
    (0..runs).filter(|&k| in_shard(k, shard, count)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_run_through_the_product_last_key_fastest() {
        let all: Vec<Vec<usize>> = (0..6).map(|k| point(k, &[2, 3])).collect();
        assert_eq!(
            all,
            [[0, 0], [0, 1], [0, 2], [1, 0], [1, 1], [1, 2]].map(|p| p.to_vec())
        );
        assert_eq!(point(4, &[5]), [4]);
    }

    #[test]
    fn every_run_is_in_exactly_one_shard() {
        for count in 1..=13 {
            for run in 0..40 {
                let owners = (1..=count).filter(|&s| in_shard(run, s, count)).count();
                assert_eq!(owners, 1, "run {run} of {count} shards");
            }
            let total: usize = (1..=count).map(|s| shard_runs(12, s, count).len()).sum();
            assert_eq!(total, 12);
        }
        assert!(!in_shard(0, 0, 3) && !in_shard(0, 4, 3));
    }
}
