"""Deployment: the standalone controller of an exported policy (numpy + onnxruntime only)."""

from .controller import PolicyFileError, Reference, RobotState, WalkController, references

__all__ = ["PolicyFileError", "Reference", "RobotState", "WalkController", "references"]
