"""Deployment: the standalone controller of an exported policy (numpy + onnxruntime only)."""

from .controller import Reference, RobotState, WalkController, references

__all__ = ["Reference", "RobotState", "WalkController", "references"]
