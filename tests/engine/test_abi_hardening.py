"""The C ABI under misuse: concurrent callers of one pool, oversized or missing buffers, NULL frees."""

from __future__ import annotations

import threading

import numpy as np
import scpcore
from scpcore.engine.binding import ffi, lib
from scpcore.engine.pool import Pool


def test_two_threads_running_one_pool_at_once_get_the_bytes_of_a_single_call(apartment: scpcore.Model) -> None:
    world = scpcore.World(apartment)
    starts = np.stack([np.frombuffer(world.sample_start(s), np.uint8) for s in (41, 42)])
    rng = np.random.default_rng(9)
    count, length = 20, 4
    dofs = rng.integers(0, apartment.dof_count, count)
    values = rng.uniform(-1.0, 1.0, (count, length))
    permutations = np.stack([rng.permutation(length) for _ in range(count)])
    start_index = np.arange(count) % 2
    with Pool(apartment, num_threads=2) as pool:
        expected = pool.run(starts, start_index, dofs, values, permutations, final_states=True)
        results: list[object] = [None, None]

        def call(slot: int) -> None:
            results[slot] = pool.run(starts, start_index, dofs, values, permutations, final_states=True)

        threads = [threading.Thread(target=call, args=(slot,)) for slot in (0, 1)]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
    for result in results:
        assert result is not None
        assert np.array_equal(result.images, expected.images)
        assert np.array_equal(result.final_states, expected.final_states)


def test_freeing_null_is_a_no_op_for_every_handle_type(tmp_path) -> None:
    # A failed call leaves its message; freeing null handles touches neither it nor the library's use afterwards.
    options = ffi.new("scp_model_options*")
    lib.scp_model_options_default(options)
    path = ffi.new("char[]", str(tmp_path / "missing.urdf").encode())
    options.robot_path = path
    model = ffi.new("scp_model**")
    assert lib.scp_model_create(options, model) != 0 and model[0] == ffi.NULL
    message = ffi.string(lib.scp_last_error())
    assert b"missing.urdf" in message
    lib.scp_model_free(ffi.NULL)
    lib.scp_world_free(ffi.NULL)
    lib.scp_renderer_free(ffi.NULL)
    lib.scp_pool_free(ffi.NULL)
    lib.scp_env_batch_free(ffi.NULL)
    assert ffi.string(lib.scp_last_error()) == message
    assert scpcore.Model("fetch").dof_count == 10


def test_a_renderer_made_on_one_thread_renders_and_is_freed_on_others(apartment: scpcore.Model) -> None:
    world = scpcore.World(apartment)
    world.sample_start(5)
    expected = scpcore.Renderer(apartment).render(world)
    made: list[scpcore.Renderer] = []
    keep_alive = threading.Event()

    def make_and_wait() -> None:  # the creating thread stays alive, as a Python finalizer's owner would
        made.append(scpcore.Renderer(apartment))
        keep_alive.wait()

    maker = threading.Thread(target=make_and_wait)
    maker.start()
    while not made:
        threading.Event().wait(0.01)
    try:
        image = made[0].render(world)  # before 0.5: eglMakeCurrent failed, the context was current on the maker
        assert np.array_equal(image, expected)
        closer = threading.Thread(target=made[0].close)
        closer.start()
        closer.join()
    finally:
        keep_alive.set()
        maker.join()
