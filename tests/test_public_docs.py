"""Every public function of ``import striptheory as st`` documents its parameters and what it
returns (``help(st.solve)`` teaches the call), and every public class has a docstring."""

import inspect
import re

import pytest

import striptheory as st

CALLABLES = [n for n in st.__all__ if callable(getattr(st, n))]


@pytest.mark.parametrize("name", CALLABLES)
def test_public_name_documents_its_parameters_and_returns(name):
    obj = getattr(st, name)
    doc = inspect.getdoc(obj) or ""
    assert len(doc) > 40, f"st.{name} has no docstring worth the name"
    if inspect.isclass(obj):
        return     # dataclasses document their fields beside them (#: comments) or in the class doc
    missing = [p for p in inspect.signature(obj).parameters
               if p not in ("args", "kwargs", "options", "ship") and not re.search(rf"\b{re.escape(p)}\b", doc)]
    assert not missing, f"st.{name}: parameters {missing} are not described in its docstring"
    assert re.search(r"\b[Rr]eturns?\b", doc), f"st.{name}: the docstring does not say what it returns"
