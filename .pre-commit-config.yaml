# The same checks as .ci/run, before each commit: `pip install -e '.[test,dev]'`, then
# `pre-commit install`, with that environment active. The hooks are local and use the ruff
# and mypy the test extra pins (`language: system`), so nothing is fetched: pre-commit
# cannot download hook repositories on machines without network access.
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: ruff check --force-exclude
        language: system
        types: [python]
      - id: mypy
        name: mypy (domains/, verify/)
        # mypy checks the files pyproject.toml names, as a whole, whenever one of them changes.
        entry: mypy
        language: system
        types: [python]
        files: ^(domains|verify)/
        pass_filenames: false
