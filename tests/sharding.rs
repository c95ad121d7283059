//! `hpopt study --shard K/N` and `hpopt merge`: the shards of a bound study
//! merged give the very case table, trade-off and ranking of one run.

mod common;

#[test]
fn three_bound_study_shards_merge_into_the_files_of_one_run() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let bs = common::config_path("bound_study.toml");
    let b = bs.to_str().expect("utf8");
    let o = common::hpopt(d, &["study", b, "--out", "whole"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    for k in 0..3 {
        let o = common::hpopt(
            d,
            &[
                "study",
                b,
                "--shard",
                &format!("{k}/3"),
                "--out",
                &format!("s{k}"),
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
        assert!(common::stdout(&o).contains(&format!("shard {k}/3")));
    }
    let o = common::hpopt(d, &["merge", "s2", "s0", "s1", "--out", "merged"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    for f in ["cases.csv", "tradeoff.csv", "subsets_ranked.csv"] {
        let a = std::fs::read(d.join("whole").join(f)).expect("whole");
        let m = std::fs::read(d.join("merged").join(f)).expect("merged");
        assert!(a == m, "{f} differs between one run and the merged shards");
    }
    // Case i ran in shard i mod 3.
    let cases = std::fs::read_to_string(d.join("s1/cases.json")).expect("cases");
    let v: serde_json::Value = serde_json::from_str(&cases).expect("json");
    assert!(v
        .as_array()
        .expect("array")
        .iter()
        .all(|c| c["index"].as_u64().expect("index") % 3 == 1));
    let o = common::hpopt(d, &["merge", "s0", "s1", "--out", "bad"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(common::stderr(&o).contains("shard 2/3 is missing"));
}
