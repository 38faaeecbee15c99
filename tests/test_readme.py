"""The README's Python tour runs as written (keeps the documentation true)."""
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_readme_python_blocks_run():
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) >= 2
    ns: dict = {}
    for code in blocks:
        exec(compile(code, "README.md", "exec"), ns)  # noqa: S102 - our own documentation
    eq, r = ns["eq"], ns["r"]
    assert round(eq.pitch_deg) == -23 and r.summary["legs"] == 4
    assert len(ns["df"]) == 2001
