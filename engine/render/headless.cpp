// Headless drawing to files (headless.hpp).
#include "render/headless.hpp"

namespace rosemotion::render {

namespace {
RendererOptions with_antialias(bool antialias) {
    RendererOptions o;
    o.antialias = antialias;
    return o;
}
}  // namespace

HeadlessRenderer::HeadlessRenderer(int width, int height, bool antialias)
    : context(1, 1), renderer(context.proc_loader(), with_antialias(antialias)), target(renderer.gl(), width, height) {
    target.bind();
}

Image HeadlessRenderer::grab() const {
    Image img;
    target.read(img);
    return img;
}

PngWriterThread::PngWriterThread(int level) : level_(level), worker_([this] { loop(); }) {}

PngWriterThread::~PngWriterThread() {
    try {
        finish();
    } catch (...) {}
}

void PngWriterThread::push(std::string path, Image img) {
    std::unique_lock lk(mu_);
    space_.wait(lk, [&] { return jobs_.size() < 2 || error_; });
    if (error_) std::rethrow_exception(error_);
    jobs_.push_back({std::move(path), std::move(img)});
    ready_.notify_one();
}

void PngWriterThread::finish() {
    {
        std::unique_lock lk(mu_);
        if (done_) return;
        done_ = true;
        ready_.notify_one();
    }
    worker_.join();
    if (error_) std::rethrow_exception(error_);
}

void PngWriterThread::loop() {
    for (;;) {
        Job job;
        {
            std::unique_lock lk(mu_);
            ready_.wait(lk, [&] { return !jobs_.empty() || done_; });
            if (jobs_.empty()) return;
            job = std::move(jobs_.front());
            jobs_.pop_front();
            space_.notify_one();
        }
        try {
            write_png(job.path, job.image, level_);
        } catch (...) {
            std::lock_guard lk(mu_);
            if (!error_) error_ = std::current_exception();
            jobs_.clear();
            space_.notify_all();
            return;
        }
    }
}

}  // namespace rosemotion::render
