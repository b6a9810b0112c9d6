"""flexring at the scale of a cluster, with Dask (``pip install flexring[dask]``).

- :func:`sweep` splits a sweep's cases into partitions; each Dask task runs the Rust sweep
  (:func:`flexring.sweep`) on its partition and writes one Parquet file of the dataset.
- :func:`estimate` runs the streaming estimator over many recordings (CSV or Parquet, one
  task per file) into a Parquet dataset of per-revolution estimates: the fleet-data case.

Both take a ``dask.distributed.Client``: a local one (``Client(LocalCluster(n_workers=2))``),
or one on a real cluster, e.g. ``Client("tcp://scheduler:8786")`` or
``Client(SSHCluster(["host0", "host1", "host2"]))``; the workers need flexring installed and
the output folder on a file system they share (or an object store URL pyarrow can write).
"""

import os

import flexring


def _sweep_part(params, grid, start, stop, path, kwargs):
    import pyarrow.parquet as pq

    table = flexring.sweep(params, grid, start=start, stop=stop, arrow=True, **kwargs)
    tmp = f"{path}.tmp"
    pq.write_table(table, tmp)
    os.replace(tmp, path)
    return path, table.num_rows


def sweep(params, grid, client, path, partition_size=65536, threads=None, progress=None, **kwargs):
    """The sweep of ``grid`` (as :func:`flexring.sweep`) over the workers of ``client``, into
    the Parquet dataset folder ``path`` (``part-00000.parquet``, ... in case order), rows
    equal to the local sweep's. ``partition_size`` cases per task, rounded up to a multiple
    of ``flexring._flexring.WARM_BLOCK``; ``threads`` per task (default: every core of the
    worker); ``progress(done, total)``, if given, is called with the cases done as each
    partition completes; other keywords go to :func:`flexring.sweep`. Returns a
    ``dask.dataframe`` over the dataset (the files' row order is the cases' order).
    """
    import dask.dataframe as dd

    block = flexring._flexring.WARM_BLOCK
    size = max(block, -(-int(partition_size) // block) * block)
    n = flexring.sweep_len(grid)
    os.makedirs(path, exist_ok=True)
    parts = [(i, lo, min(lo + size, n)) for i, lo in enumerate(range(0, n, size))]
    futures = [
        client.submit(_sweep_part, params, grid, lo, hi,
                      os.path.join(path, f"part-{i:05d}.parquet"),
                      dict(kwargs, threads=threads), pure=False)
        for i, lo, hi in parts
    ]
    if progress is not None:
        for cases in _report(futures, lambda r: r[1]):
            progress(cases, n)
    done = client.gather(futures)
    return dd.read_parquet([p for p, _ in done])


def _estimate_file(params, file, kwargs, out):
    import numpy as np
    import pyarrow as pa
    import pyarrow.parquet as pq

    record = flexring.read_record(file)
    sensor = record["sensor"]
    column = {"strain": "strain", "laser": "dz_m", "accel": "a_r_mps2"}[sensor]
    t = record["t_s"]
    rate = kwargs.pop("sample_rate_hz", None)
    if rate is None:
        cond = record["conditions"].get("sample_rate_hz")
        rate = float(cond) if cond is not None else 1.0 / float(np.median(np.diff(t[:17])))
    est = flexring.StreamEstimator(params, rate, sensor=sensor, **kwargs)
    revs = est.push(record[column], p0_pa=record.get("p0_pa")) + est.finish()
    table = revs.to_arrow()
    table = table.add_column(0, pa.field("file", pa.string()), pa.array([file] * len(revs), pa.string()))
    tmp = f"{out}.tmp"
    pq.write_table(table, tmp)
    os.replace(tmp, out)
    return out, len(revs)


def _report(futures, count):
    """The work done as the ``futures`` complete: the running sum of ``count(result)``."""
    from dask.distributed import as_completed

    done = 0
    for f in as_completed(futures):
        done += count(f.result())
        yield done


def estimate(files, params, client, path, progress=None, **kwargs):
    """The streaming estimator (:class:`flexring.StreamEstimator`, keywords as it takes, and
    ``sample_rate_hz``: default the record's ``# sample_rate_hz=`` line or its time steps)
    over each recording of ``files`` (CSV or Parquet, read by :func:`flexring.read_record`),
    one task per file, into the Parquet dataset folder ``path``: one row per revolution with
    its ``file`` and the columns of :meth:`flexring.Rows.to_arrow` (units as field metadata,
    ``flags`` a list of names). ``progress(done, total)``, if given, is called with the files
    done as each completes. Returns a ``dask.dataframe``.
    """
    import dask.dataframe as dd

    os.makedirs(path, exist_ok=True)
    futures = [
        client.submit(_estimate_file, params, f, dict(kwargs),
                      os.path.join(path, f"part-{i:05d}.parquet"), pure=False)
        for i, f in enumerate(files)
    ]
    if progress is not None:
        for done in _report(futures, lambda r: 1):
            progress(done, len(futures))
    done = client.gather(futures)
    return dd.read_parquet([p for p, _ in done])
