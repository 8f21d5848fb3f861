"""Rigid bodies and the engines that move them, behind one engine-neutral interface.

* :mod:`~sphlink.multibody.system` — the immutable description of the mechanical system;
* :mod:`~sphlink.multibody.interface` — the engine protocol (the only module the coupling imports);
* :mod:`~sphlink.multibody.rigid` — the built-in engine: free rigid bodies (Newton–Euler).
"""
