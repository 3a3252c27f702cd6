//! `--shard`: which slice of the grid this process runs, from the command line (`I/N`) or from
//! the batch scheduler's environment: a Slurm job array's task (`--shard slurm`) or a pod of a
//! Kubernetes Indexed Job (`--shard k8s --shard-count N`).
//!
//! The scheduler is named, not guessed: a stray variable (a CI runner inside a Slurm
//! allocation, a pod template reused elsewhere) never picks the slice, and every refusal names
//! the variables of the scheduler asked for, with their values. A Slurm array's tasks may be
//! numbered from any MIN (`--array=1-8`): the shard is `SLURM_ARRAY_TASK_ID − MIN` of
//! `SLURM_ARRAY_TASK_COUNT`, and a stepped or listed array (`--array=0-15:4`, `--array=1,3,5`)
//! is refused, since its tasks would leave grid points out. An Indexed Job sets only the index
//! (`JOB_COMPLETION_INDEX`, 0 to completions − 1), so the count, the Job's `completions`, is
//! given with `--shard-count`. `--shard I/N` in an environment that names another slice is
//! refused too: it is the mistake of a 1-based array written as `$SLURM_ARRAY_TASK_ID/N`.

use crate::sweep::Shard;

/// The Slurm array variables: the task's id, the lowest and highest ids, how many tasks, the
/// step between ids.
const SLURM_ID: &str = "SLURM_ARRAY_TASK_ID";
const SLURM_MIN: &str = "SLURM_ARRAY_TASK_MIN";
const SLURM_MAX: &str = "SLURM_ARRAY_TASK_MAX";
const SLURM_COUNT: &str = "SLURM_ARRAY_TASK_COUNT";
const SLURM_STEP: &str = "SLURM_ARRAY_TASK_STEP";

/// The index of a pod of a Kubernetes Indexed Job (`completionMode: Indexed`).
const K8S_INDEX: &str = "JOB_COMPLETION_INDEX";

/// The slice `--shard` and `--shard-count` name, reading the scheduler's variables through
/// `env` (the process environment in use, a map in tests); `None` and no `--shard-count`: the
/// whole grid. Every refusal names what is wrong and its value.
pub(super) fn resolve(
    shard: Option<&str>,
    shard_count: Option<&str>,
    env: impl Fn(&str) -> Option<String>,
) -> std::result::Result<Shard, String> {
    let env = Env(&env);
    match (shard, shard_count) {
        (Some("k8s"), Some(n)) => env.k8s(n),
        (Some("k8s"), None) => Err(
            "--shard k8s needs --shard-count N, the Indexed Job's completions (Kubernetes gives \
             a pod only its index, JOB_COMPLETION_INDEX)"
                .into(),
        ),
        (_, Some(n)) => Err(format!(
            "--shard-count {n} goes with --shard k8s (a Slurm array gives its count in \
             {SLURM_COUNT}; --shard I/N gives N)"
        )),
        (Some("slurm"), None) => env.slurm(),
        (Some(text), None) => {
            let s = parse_i_of_n(text)?;
            env.agrees_with(text, s)?;
            Ok(s)
        }
        (None, None) => Ok(Shard::WHOLE),
    }
}

/// Parses `I/N` (0 <= I < N).
fn parse_i_of_n(text: &str) -> std::result::Result<Shard, String> {
    let (i, n) = text
        .split_once('/')
        .ok_or_else(|| format!("--shard {text}: expected I/N, slurm or k8s"))?;
    let index: usize = i
        .parse()
        .map_err(|_| format!("--shard {text}: I is not a whole number"))?;
    let count: usize = n
        .parse()
        .map_err(|_| format!("--shard {text}: N is not a whole number"))?;
    if count == 0 || index >= count {
        return Err(format!("--shard {text}: need 0 <= I < N"));
    }
    Ok(Shard { index, count })
}

/// The scheduler's variables, as `resolve`'s caller reads them.
struct Env<'a>(&'a dyn Fn(&str) -> Option<String>);

impl Env<'_> {
    /// Variable `name` as a whole number; unset is refused with `unset`'s words.
    fn whole(&self, name: &str, unset: &str) -> std::result::Result<usize, String> {
        let v = (self.0)(name).ok_or_else(|| format!("{name} is not set: {unset}"))?;
        v.trim()
            .parse()
            .map_err(|_| format!("{name}={v:?} is not a whole number"))
    }

    /// The task of a Slurm job array: index `ID − MIN` of `COUNT`, the array contiguous.
    fn slurm(&self) -> std::result::Result<Shard, String> {
        let pre = "--shard slurm";
        let set_with_id = format!("Slurm sets it in every task of a job array, with {SLURM_ID}");
        let id = self
            .whole(
                SLURM_ID,
                "--shard slurm runs in a task of a Slurm job array (sbatch --array=0-7)",
            )
            .map_err(|m| format!("{pre}: {m}"))?;
        let [min, max, count] = [SLURM_MIN, SLURM_MAX, SLURM_COUNT].map(|n| {
            self.whole(n, &set_with_id)
                .map_err(|m| format!("{pre}: {m}"))
        });
        let (min, max, count) = (min?, max?, count?);
        if let Some(step) = (self.0)(SLURM_STEP).filter(|s| s.trim() != "1") {
            return Err(format!(
                "{pre}: {SLURM_STEP}={step}: a stepped array (--array={min}-{max}:{step}) leaves \
                 grid points out; give every task of a contiguous one (--array={min}-{max})"
            ));
        }
        if count == 0 {
            return Err(format!("{pre}: {SLURM_COUNT}=0: an array of no tasks"));
        }
        if max < min || max - min + 1 != count {
            return Err(format!(
                "{pre}: {SLURM_COUNT}={count}, but {SLURM_MIN}={min} to {SLURM_MAX}={max} span \
                 {} ids: the array is stepped or a list (--array=1,3,5), which leaves grid points \
                 out; give a contiguous one (--array=MIN-MAX)",
                (max + 1).saturating_sub(min)
            ));
        }
        if id < min || id > max {
            return Err(format!(
                "{pre}: {SLURM_ID}={id} is outside the array's {SLURM_MIN}={min} to \
                 {SLURM_MAX}={max}"
            ));
        }
        Ok(Shard {
            index: id - min,
            count,
        })
    }

    /// The pod of a Kubernetes Indexed Job: index `JOB_COMPLETION_INDEX` of `--shard-count`.
    fn k8s(&self, count_text: &str) -> std::result::Result<Shard, String> {
        let pre = "--shard k8s";
        let count: usize = count_text.trim().parse().map_err(|_| {
            format!(
                "{pre}: --shard-count {count_text:?} is not a whole number (the Job's completions)"
            )
        })?;
        if count == 0 {
            return Err(format!(
                "{pre}: --shard-count 0: a Job of no completions runs no grid point"
            ));
        }
        let index = self
            .whole(
                K8S_INDEX,
                "--shard k8s runs in a pod of a Kubernetes Indexed Job (completionMode: Indexed)",
            )
            .map_err(|m| format!("{pre}: {m}"))?;
        if index >= count {
            return Err(format!(
                "{pre}: {K8S_INDEX}={index} is not below --shard-count {count}: give the Job's \
                 completions as --shard-count"
            ));
        }
        Ok(Shard { index, count })
    }

    /// Refuses `--shard text` (parsed: `s`) in a scheduler's task that is another slice: a
    /// Slurm array task (`--shard slurm`'s slice) or an Indexed Job's pod (its index).
    fn agrees_with(&self, text: &str, s: Shard) -> std::result::Result<(), String> {
        let hint = "give one of the two (to run other slices in one task, unset the variable \
                    for the cosim command: env -u VARIABLE cosim ...)";
        if let Some(id) = (self.0)(SLURM_ID) {
            let env = self.slurm().map_err(|m| {
                format!("--shard {text} in a Slurm array task ({SLURM_ID}={id}): {m}")
            })?;
            if env != s {
                return Err(format!(
                    "--shard {text}, but this Slurm array task ({SLURM_ID}={id}, {SLURM_MIN}={}, \
                     {SLURM_COUNT}={}) is shard {}/{} (--shard slurm): {hint}",
                    (self.0)(SLURM_MIN).unwrap_or_default(),
                    env.count,
                    env.index,
                    env.count
                ));
            }
        }
        if let Some(v) = (self.0)(K8S_INDEX) {
            let index = self
                .whole(K8S_INDEX, "")
                .map_err(|m| format!("--shard {text} in an Indexed Job's pod: {m}"))?;
            if index != s.index {
                return Err(format!(
                    "--shard {text}, but this pod of an Indexed Job is {K8S_INDEX}={v} \
                     (--shard k8s --shard-count {}): {hint}",
                    s.count
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `resolve` with the variables `vars` set and no others.
    fn with(
        shard: Option<&str>,
        count: Option<&str>,
        vars: &[(&str, &str)],
    ) -> std::result::Result<Shard, String> {
        resolve(shard, count, |k| {
            vars.iter()
                .find(|(n, _)| *n == k)
                .map(|(_, v)| v.to_string())
        })
    }

    fn slurm(id: &str, min: &str, max: &str, count: &str) -> Vec<(&'static str, String)> {
        vec![
            (SLURM_ID, id.into()),
            (SLURM_MIN, min.into()),
            (SLURM_MAX, max.into()),
            (SLURM_COUNT, count.into()),
        ]
    }

    fn slurm_shard(vars: &[(&'static str, String)]) -> std::result::Result<Shard, String> {
        let vars: Vec<(&str, &str)> = vars.iter().map(|(k, v)| (*k, v.as_str())).collect();
        with(Some("slurm"), None, &vars)
    }

    fn shard(index: usize, count: usize) -> Shard {
        Shard { index, count }
    }

    #[test]
    fn i_of_n_parses_and_no_shard_is_the_whole_grid() {
        assert_eq!(with(Some("1/3"), None, &[]), Ok(shard(1, 3)));
        assert_eq!(with(None, None, &[(SLURM_ID, "3")]), Ok(Shard::WHOLE));
        for bad in ["3/3", "0/0", "1", "a/2", "1/b", "-1/2"] {
            assert!(with(Some(bad), None, &[]).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_slurm_array_gives_id_minus_min_of_count() {
        assert_eq!(slurm_shard(&slurm("0", "0", "7", "8")), Ok(shard(0, 8)));
        assert_eq!(slurm_shard(&slurm("1", "1", "4", "4")), Ok(shard(0, 4)));
        assert_eq!(slurm_shard(&slurm("4", "1", "4", "4")), Ok(shard(3, 4)));
        let mut stepped_one = slurm("5", "3", "6", "4");
        stepped_one.push((SLURM_STEP, "1".into()));
        assert_eq!(slurm_shard(&stepped_one), Ok(shard(2, 4)));
    }

    #[test]
    fn a_wrong_slurm_environment_is_refused_naming_the_variable_and_its_value() {
        let mut stepped = slurm("4", "0", "12", "4");
        stepped.push((SLURM_STEP, "4".into()));
        for (vars, needle) in [
            (vec![], "SLURM_ARRAY_TASK_ID is not set"),
            (
                slurm("x", "0", "3", "4"),
                "SLURM_ARRAY_TASK_ID=\"x\" is not a whole number",
            ),
            (
                slurm("1", "", "3", "4"),
                "SLURM_ARRAY_TASK_MIN=\"\" is not a whole number",
            ),
            (slurm("1", "0", "3", "0"), "SLURM_ARRAY_TASK_COUNT=0"),
            (
                stepped,
                "SLURM_ARRAY_TASK_STEP=4: a stepped array (--array=0-12:4)",
            ),
            (
                slurm("3", "1", "5", "3"),
                "SLURM_ARRAY_TASK_COUNT=3, but SLURM_ARRAY_TASK_MIN=1 to SLURM_ARRAY_TASK_MAX=5 span 5 ids",
            ),
            (
                slurm("9", "1", "4", "4"),
                "SLURM_ARRAY_TASK_ID=9 is outside",
            ),
        ] {
            let e = slurm_shard(&vars).unwrap_err();
            assert!(e.contains(needle), "{vars:?}: {e}");
        }
        let partial = [(SLURM_ID, "1")];
        let e = with(Some("slurm"), None, &partial).unwrap_err();
        assert!(e.contains("SLURM_ARRAY_TASK_MIN is not set"), "{e}");
        let e = with(Some("slurm"), Some("4"), &partial).unwrap_err();
        assert!(e.contains("--shard-count 4 goes with --shard k8s"), "{e}");
    }

    #[test]
    fn an_indexed_job_gives_its_index_of_the_stated_count() {
        let pod = [(K8S_INDEX, "2")];
        assert_eq!(with(Some("k8s"), Some("4"), &pod), Ok(shard(2, 4)));
        for (count, vars, needle) in [
            (None, &pod[..], "--shard k8s needs --shard-count N"),
            (
                Some("four"),
                &pod[..],
                "--shard-count \"four\" is not a whole number",
            ),
            (Some("0"), &pod[..], "--shard-count 0"),
            (
                Some("2"),
                &pod[..],
                "JOB_COMPLETION_INDEX=2 is not below --shard-count 2",
            ),
            (Some("4"), &[], "JOB_COMPLETION_INDEX is not set"),
            (
                Some("4"),
                &[(K8S_INDEX, "-1")],
                "JOB_COMPLETION_INDEX=\"-1\" is not a whole number",
            ),
        ] {
            let e = with(Some("k8s"), count, vars).unwrap_err();
            assert!(e.contains(needle), "{count:?} {vars:?}: {e}");
        }
        let e = with(None, Some("4"), &pod).unwrap_err();
        assert!(e.contains("goes with --shard k8s"), "{e}");
    }

    #[test]
    fn i_of_n_is_refused_where_the_scheduler_names_another_slice() {
        let task = slurm("2", "1", "4", "4");
        let task: Vec<(&str, &str)> = task.iter().map(|(k, v)| (*k, v.as_str())).collect();
        assert_eq!(with(Some("1/4"), None, &task), Ok(shard(1, 4)));
        let e = with(Some("2/4"), None, &task).unwrap_err();
        assert!(
            e.contains("--shard 2/4, but this Slurm array task (SLURM_ARRAY_TASK_ID=2, SLURM_ARRAY_TASK_MIN=1, SLURM_ARRAY_TASK_COUNT=4) is shard 1/4"),
            "{e}"
        );
        let e = with(Some("1/8"), None, &task).unwrap_err();
        assert!(e.contains("is shard 1/4"), "{e}");
        let e = with(Some("0/4"), None, &[(SLURM_ID, "0")]).unwrap_err();
        assert!(e.contains("SLURM_ARRAY_TASK_MIN is not set"), "{e}");
        let pod = [(K8S_INDEX, "1")];
        assert_eq!(with(Some("1/3"), None, &pod), Ok(shard(1, 3)));
        let e = with(Some("0/3"), None, &pod).unwrap_err();
        assert!(
            e.contains("--shard 0/3, but this pod of an Indexed Job is JOB_COMPLETION_INDEX=1"),
            "{e}"
        );
        let e = with(Some("0/3"), None, &[(K8S_INDEX, "x")]).unwrap_err();
        assert!(
            e.contains("JOB_COMPLETION_INDEX=\"x\" is not a whole number"),
            "{e}"
        );
    }
}
