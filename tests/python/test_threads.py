"""The same bits on any thread count, and from several Python threads at once (the
GIL is released while FELT works)."""

import threading

import numpy as np

import felt

x = felt.identity()
CLOUD = felt.sphere((0, 0, 0), 1) + 0.4 * felt.fractalsum(felt.compose(felt.perlin(), 2 * x), 5)
P = np.random.default_rng(11).uniform(-1.5, 1.5, (200_000, 3)).astype(np.float32)
D = felt.Domain((-1.5, -1.5, -1.5), (3, 3, 3), cells=(40, 40, 40))


def each_thread_count(compute):
    results = []
    for n in (1, 2, 3):
        felt.set_threads(n)
        assert felt.threads() == n
        results.append(compute())
    return results


def test_evaluation_sampling_and_rendering_do_not_depend_on_threads():
    for a, b in zip(*[iter(each_thread_count(lambda: CLOUD(P)))] * 2):
        assert np.array_equal(a, b)
    one, two, three = each_thread_count(lambda: felt.grad(CLOUD)(P))
    assert np.array_equal(one, two) and np.array_equal(one, three)
    one, two, three = each_thread_count(lambda: felt.sample(CLOUD, D))
    assert np.array_equal(one, two) and np.array_equal(one, three)
    cam = felt.camera((0, 0, 4), (0, 0, 0), (0, 1, 0), 40, 24, 16)
    one, two, three = each_thread_count(lambda: felt.render(cam, 4 * felt.mask(CLOUD), D, step=0.05))
    assert np.array_equal(one, two) and np.array_equal(one, three)


def test_python_threads_evaluate_concurrently():
    expected = CLOUD(P)
    results = [None] * 4

    def work(i):
        results[i] = CLOUD(P)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(np.array_equal(r, expected) for r in results)
