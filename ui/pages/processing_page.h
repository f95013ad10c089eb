// The processing page (issue 15, "Processing"): the queue of artifacts, each with its stage and
// a progress bar, cancel one or all; a failure stays on its row with its message. The queue
// and its worker threads are ProcessingQueue's.
#pragma once

#include <QWidget>

class QLabel;
class QPushButton;
class QTableView;

namespace lithoscan::ui {

class ProcessingQueue;

class ProcessingPage : public QWidget {
    Q_OBJECT

public:
    ProcessingPage(ProcessingQueue& queue, QWidget* parent = nullptr);

private:
    ProcessingQueue& queue_;
    QTableView* table_;
    QPushButton *cancel_, *cancelAll_;
    QLabel* summary_;
};

}  // namespace lithoscan::ui
