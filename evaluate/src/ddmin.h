// Zeller's ddmin, the search both reducers run (reduce.cpp over a scene's items, reduce_trace.cpp over a
// trace's calls). Private to evaluate/.
#pragma once

#include "ffconform/error.h"

#include <algorithm>
#include <cstddef>
#include <functional>
#include <iterator>
#include <vector>

namespace ffc {

// Whether the candidate without `removed` (item positions, ascending) was kept; `alive` holds the items the
// input in force still has. An Error stops the search.
using TryRemoving = std::function<Result<bool>(const std::vector<std::size_t>& removed,
                                               const std::vector<std::size_t>& alive)>;

// ddmin over `count` items. Each chunk is tried alone, then removed; on no success the chunks are halved,
// down to single items. After a chunk is removed the next try is the chunk that followed it (the others come
// round again after), not the first: a failure that needs few items then costs one pass over the items, not
// one per item removed. Stops when `bounded` says so.
inline Status ddmin(std::size_t count, const TryRemoving& try_removing,
                    const std::function<bool()>& bounded) {
    std::vector<std::size_t> alive(count);
    for (std::size_t i = 0; i < count; ++i)
        alive[i] = i;
    std::size_t n = 2;
    std::size_t resume = 0; // the chunk to try removing first
    while (!alive.empty() && !bounded()) {
        const std::size_t chunks = std::min(n, alive.size());
        auto chunk = [&](std::size_t k) {
            const std::size_t from = alive.size() * k / chunks, to = alive.size() * (k + 1) / chunks;
            return std::vector<std::size_t>(alive.begin() + std::ptrdiff_t(from),
                                            alive.begin() + std::ptrdiff_t(to));
        };
        auto removing = [&](const std::vector<std::size_t>& keep) {
            std::vector<std::size_t> removed;
            for (std::size_t i = 0; i < count; ++i)
                if (!std::binary_search(alive.begin(), alive.end(), i) ||
                    !std::binary_search(keep.begin(), keep.end(), i))
                    removed.push_back(i);
            return removed;
        };
        bool progress = false;
        // A chunk alone (only where that is not the same as removing the other chunk).
        for (std::size_t k = 0; resume == 0 && chunks > 2 && k < chunks && !progress; ++k) {
            const std::vector<std::size_t> keep = chunk(k);
            auto tried = try_removing(removing(keep), alive);
            if (!tried) return tried.error();
            if (*tried) {
                alive = keep;
                n = 2;
                progress = true;
            }
        }
        for (std::size_t i = 0; i < chunks && !progress; ++i) {
            const std::size_t k = (resume + i) % chunks;
            const std::vector<std::size_t> gone = chunk(k);
            std::vector<std::size_t> keep;
            std::set_difference(alive.begin(), alive.end(), gone.begin(), gone.end(),
                                std::back_inserter(keep));
            auto tried = try_removing(removing(keep), alive);
            if (!tried) return tried.error();
            if (*tried) {
                alive = keep;
                n = std::max<std::size_t>(chunks - 1, 2);
                resume = k;
                progress = true;
            }
        }
        if (progress) continue;
        resume = 0;
        if (chunks >= alive.size()) break;
        n = std::min(2 * chunks, alive.size());
    }
    return Ok{};
}

} // namespace ffc
