"""The studies of scripts/validate.py's registry (`--only NAME`), one module
each: add_options(group) adds the study's own command-line options to
validate.py's, run(runner, quick) -> (rows, pages) runs it through the
script_support.Runner and returns its rows for the summary table and its
pages ({file name: markdown}) for validate.py to write into --out; the
study saves its figures into runner.out itself."""
