"""The exercise checker behind ``fdlab check`` and ``fdlab grade``.

Modules (each small, one concept):

``registry``   the exercises, in course order (one :class:`~registry.Exercise` each)
``api``        what an exercise's ``check.py`` uses: ``Call``, ``Results``, ``check``, ``close``
``cases``      random drives, states and currents shared by the checks
``protocol``   the JSON that crosses the process boundary (inputs out, values back)
``runner``     the sandboxed student process: limits, timeout, output capture, outcomes
``_child``     the script that runs inside that process
``integrity``  undo what student code does to the checker's own files
``checking``   one file against one exercise; the self-test
``verdict``    check and exercise results, their JSON (exercism ``results.json`` shape)
``report``     the text a student reads
``workspace``  where the student's exercises live, status, reset, hints
``watch``      re-check on save
``grading``    batch grading of a submissions folder

This package imports only the standard library and numpy at import time; the student
process imports it too.
"""
