// PointFeeder: a large cloud given to a PointStreamActor a slice per frame (issue 15: the UI
// thread never stalls more than 50 ms).
//
// Appending a board of 1.4 M points at once made its first frame upload every chunk: 455 ms of
// the UI thread on a software renderer, and on a GPU a visible hitch. Fed a slice per tick, each
// frame uploads only the chunks the slice reached, and the board fills in within about a second.
// The points can also be made a slice at a time (a Fill), so that colouring a board is spread
// over the ticks too. A new feed (or stop()) replaces the one still running.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <QObject>
#include <QTimer>

namespace lithoscan::ui {

class PointStreamActor;
class VtkViewport;

class PointFeeder : public QObject {
    Q_OBJECT
public:
    static constexpr std::size_t kDefaultSlice = 65536;  // points a tick: half a chunk
    static constexpr int kTickMs = 40;

    PointFeeder(PointStreamActor& cloud, VtkViewport& view, QObject* parent = nullptr);

    // Writes points [first, first + n) of the cloud: 3 floats and 3 bytes a point.
    using Fill = std::function<void(std::size_t first, std::size_t n, float* xyz, std::uint8_t* rgb)>;

    // Clears the cloud and appends `count` points made by `fill` over the next ticks; the first
    // slice at once.
    void feed(std::size_t count, Fill fill);
    // The same for points given whole: xyz (3 floats a point) with rgb (3 bytes a point).
    void feed(std::vector<float> xyz, std::vector<std::uint8_t> rgb);
    // Stops feeding (the cloud keeps what it has) and drops the rest.
    void stop();
    bool feeding() const noexcept { return next_ < count(); }
    void setSlice(std::size_t points) { slice_ = points > 0 ? points : 1; }

signals:
    void finished();  // every point appended

private:
    std::size_t count() const noexcept { return count_; }
    void appendSlice();

    PointStreamActor& cloud_;
    VtkViewport& view_;
    QTimer timer_;
    Fill fill_;
    std::size_t count_ = 0;
    std::vector<float> xyz_;         // the slice being appended
    std::vector<std::uint8_t> rgb_;
    std::size_t next_ = 0;
    std::size_t slice_ = kDefaultSlice;
};

}  // namespace lithoscan::ui
