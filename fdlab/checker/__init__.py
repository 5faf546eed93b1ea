"""The exercise checker behind ``fdlab check`` and ``fdlab grade``.

Modules (each small, one concept):

``registry``    the exercises, in course order, each declared by its ``exercise.toml``
``api``         what an exercise's ``check.py`` uses: ``Call``, ``Results``, ``check``, ``close``
``cases``       random drives, states and currents shared by the checks
``protocol``    the data that crosses the sandbox boundary (inputs out, plain values back)
``harness``     the standalone script that runs the student's file inside the sandbox
``closure``     the fdlab modules an exercise allows, and the filtered copy of fdlab
``sandbox``     the allow-list of host paths the sandbox is built from
``isolation``   bubblewrap, unshare (``mountns``) or process mode, and which one works
``runner``      one sandboxed run: staging, limits, timeout, output capture, outcomes
``integrity``   hashes of everything the checker trusts; undo what a run changed
``submission``  reading a ``.py`` or ``.ipynb`` submission (no symbolic links)
``teacher``     the teacher's folder of reference solutions (never shipped)
``checking``    one submission against one exercise; the self-test; in-process checks
``checkpoint``  a value a notebook asks for, judged in place (declared in ``checkpoints/nbNN.py``)
``verdict``     check and exercise results, their JSON (exercism ``results.json`` shape)
``report``      the text a student reads
``workspace``   where the student's exercises live, status, reset, hints
``watch``       re-check on save
``grading``     batch grading of a submissions folder: detailed CSV, reports, gradebook
"""
