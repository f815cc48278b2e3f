"""The index of the built-in component types is the one the component rooms give now."""
from components import registry


def test_the_index_of_the_builtin_types_is_current():
    assert registry.INDEX_FILE.read_text() == registry.index_source(), \
        "components/type_index.py is out of date: python3 -m components.registry writes it"


def test_a_named_type_is_the_one_the_rooms_define():
    assert registry.component_type("Battery") is registry.component_types()["Battery"]
    assert registry.component_type("Nothing") is None
