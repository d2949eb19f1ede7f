"""The validator: scenes → draw calls → engines → comparison → report.

Data flows one way: ``draw`` binds a scene to the manifest and builds the
DrawCall every engine receives; ``executor`` runs each backend in its own
child process (a crash is isolated and reported); ``toolchain.compare``
judges; ``toolchain.report`` writes HTML, JSON and JUnit.  Engines only draw.
"""
