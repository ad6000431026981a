"""The errors a user can cause, re-exported from the ground floor (`domains.errors`)."""

from domains.errors import (
                            CompileError,
                            FoonFormatError,
                            HybridPlanError,
                            InvalidInputError,
                            UnknownNameError,
                            UnsupportedMotionError,
)

__all__ = ["CompileError", "FoonFormatError", "HybridPlanError", "InvalidInputError",
           "UnknownNameError", "UnsupportedMotionError"]
