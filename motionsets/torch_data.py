"""The PyTorch adapter: windows of a dataset as a map-style ``torch`` dataset and a loader that fetches whole
batches. Used through :meth:`motionsets.Dataset.torch_dataset` and :meth:`motionsets.Dataset.dataloader`; it is
the only module of the read side that imports torch (the ``torch`` extra), so loading a dataset never does."""

from __future__ import annotations

import numpy as np
import torch


class WindowDataset(torch.utils.data.Dataset):
    """Windows ``X`` ``(N, window, n_in)`` and targets ``Y`` ``(N, n_out)`` as float32 tensors. An int index
    gives one ``(x, y)`` pair; a 1-D tensor, list or array of indices gives a whole batch in one ``index_select``
    (what :func:`window_dataloader` feeds it)."""

    def __init__(self, inputs: np.ndarray, targets: np.ndarray):
        if len(inputs) != len(targets):
            raise ValueError(f"X has {len(inputs)} windows but Y has {len(targets)} targets")
        self.inputs = torch.from_numpy(np.ascontiguousarray(inputs, dtype=np.float32))
        self.targets = torch.from_numpy(np.ascontiguousarray(targets, dtype=np.float32))

    def __len__(self) -> int:
        return self.inputs.shape[0]

    def __getitem__(self, index):
        if isinstance(index, (int, np.integer, slice)):
            return self.inputs[index], self.targets[index]
        index = torch.as_tensor(index, dtype=torch.long)
        return self.inputs.index_select(0, index), self.targets.index_select(0, index)


class BatchIndexSampler:
    """Yields each batch as one index tensor: a slice of ``torch.randperm`` (shuffle) or of ``arange``.

    Faster than ``BatchSampler(RandomSampler(...))``, which builds a Python list of ints per batch.
    """

    def __init__(self, n: int, batch_size: int, shuffle: bool, drop_last: bool, generator: torch.Generator):
        if batch_size < 1:
            raise ValueError(f"batch_size must be >= 1, not {batch_size}")
        self.n, self.batch_size, self.shuffle, self.drop_last = n, batch_size, shuffle, drop_last
        self.generator = generator

    def __iter__(self):
        order = torch.randperm(self.n, generator=self.generator) if self.shuffle else torch.arange(self.n)
        batches = order.split(self.batch_size)
        if self.drop_last and batches and len(batches[-1]) < self.batch_size:
            batches = batches[:-1]
        # A generator: the permutation is drawn at the first batch, not when iter() is called (DataLoader's
        # worker iterator calls iter() twice before its first batch, which would skip a permutation).
        yield from batches

    def __len__(self) -> int:
        full, rest = divmod(self.n, self.batch_size)
        return full + (1 if rest and not self.drop_last else 0)


class WindowLoader(torch.utils.data.DataLoader):
    """A DataLoader whose single-process iteration hands the dataset each batch's index tensor directly.

    With ``num_workers=0`` and no pinned memory, DataLoader's generic iterator only adds per-batch bookkeeping
    (profiler scope, fetcher, ``default_convert`` of tensors that are already tensors): about 20 us a batch, a
    quarter of the time of indexing a batch of 256 windows. The batches are the same.
    """

    def __iter__(self):
        if self.num_workers > 0 or self.pin_memory:
            return super().__iter__()
        dataset = self.dataset
        return (dataset[index] for index in self.sampler)


def window_dataloader(
    dataset: WindowDataset,
    *,
    batch_size: int = 256,
    shuffle: bool = True,
    drop_last: bool = False,
    seed: int = 0,
    num_workers: int = 0,
) -> WindowLoader:
    """A DataLoader handing ``dataset`` one index tensor per batch (one indexing per batch, no collation).

    ``shuffle`` draws a new permutation each epoch from a generator seeded with ``seed``: the sequence of
    epochs is reproducible."""
    sampler = BatchIndexSampler(
        len(dataset), batch_size, shuffle, drop_last, torch.Generator().manual_seed(seed)
    )
    return WindowLoader(dataset, batch_size=None, sampler=sampler, num_workers=num_workers)
