"""Real human motion: importers (UE_ADLdatabase, generic CSV, BVH) and the UE_ADL protocol's geometry.

Submodules are imported on use (``from motionsets.real import ue_adl``); this package imports nothing heavy.
"""

from motionsets.real.errors import ImportProblem, RealDataImportError

__all__ = ["ImportProblem", "RealDataImportError"]
