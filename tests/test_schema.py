"""`netspec schema`: the exported JSON Schema accepts every shipped file and rejects broken ones."""

import json
from pathlib import Path

import jsonschema
import pytest
import yaml

from netspec import neurons
from netspec.cli import main
from netspec.lang.spec import json_schema

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = sorted(p for p in (ROOT / "networks").rglob("*.yaml") if "overlays" not in p.parts)
SCHEMA = json_schema(set(neurons.builtin_names()))
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)


def test_schema_command_prints_the_schema(capsys):
    assert main(["schema"]) == 0
    assert json.loads(capsys.readouterr().out) == json_schema()  # with installed plugins
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


def test_shipped_schema_file_is_up_to_date():
    assert json.loads((ROOT / "networks" / "netspec.schema.json").read_text()) == SCHEMA


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_file_validates_and_has_a_modeline(path):
    text = path.read_text()
    first = text.splitlines()[0]
    assert first.startswith("# yaml-language-server: $schema=")
    target = (path.parent / first.split("=", 1)[1]).resolve()
    assert target == (ROOT / "networks" / "netspec.schema.json").resolve()
    VALIDATOR.validate(yaml.safe_load(text))


SCHEMA_BROKEN = ["03_unknown_key", "04_wrong_type", "16_unknown_type", "17_missing_key",
                 "18_bad_version", "19_bad_name", "30_top_level_list", "32_clip_order"]


@pytest.mark.parametrize("stem", SCHEMA_BROKEN)
def test_broken_files_fail_the_schema_too(stem):
    doc = yaml.safe_load((ROOT / "tests" / "data" / "invalid" / f"{stem}.yaml").read_text())
    if stem == "32_clip_order":  # an order check the schema cannot express: valid to it
        VALIDATOR.validate(doc)
        return
    assert list(VALIDATOR.iter_errors(doc)), stem
