#include "service/http_connection.hpp"

#include <algorithm>
#include <arpa/inet.h>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <netinet/in.h>
#include <optional>
#include <poll.h>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace tandem::service {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kMaxHeaderBytes = 64 * 1024;             ///< request line and headers
constexpr std::size_t kMaxDrainBytes = 4 * 1024 * 1024;        ///< read and dropped before a close
constexpr std::chrono::milliseconds kMaxDrainTime{1000};
constexpr std::chrono::milliseconds kPollSlice{100};           ///< waits notice a server stop this fast

thread_local ConnectionState* t_connection = nullptr;
thread_local bool t_reject = false;  ///< the connection pool is full: answer 503 and close

int milliseconds_until(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(left, 0, 1 << 30));
}

/// A connection's socket read and written under deadlines (httplib's SocketStream waits per read
/// only, so a client trickling a header line a second held a thread for ever).
class DeadlineStream final : public httplib::Stream {
 public:
  DeadlineStream(int sock, const ConnectionLimits& limits, const std::atomic<socket_t>& listener)
      : sock_(sock), limits_(limits), listener_(listener) {}

  /// Waits (in slices, so that a server stop is noticed) until a request starts arriving; false
  /// when the client closed, the keep-alive time passed or the server stopped.
  bool wait_for_request(const std::atomic<socket_t>& listener) {
    if (buffered() > 0) return true;
    const Clock::time_point end = Clock::now() + limits_.keep_alive_timeout;
    while (listener != INVALID_SOCKET && Clock::now() < end) {
      pollfd p{sock_, POLLIN, 0};
      const int ready = ::poll(&p, 1, std::min(milliseconds_until(end), static_cast<int>(kPollSlice.count())));
      if (ready < 0 && errno != EINTR) return false;
      if (ready > 0) return (p.revents & POLLIN) != 0;
    }
    return false;
  }

  void begin_request(ConnectionState& state) {
    state_ = &state;
    const Clock::time_point now = Clock::now();
    header_deadline_ = now + limits_.header_timeout;
    request_deadline_ = now + limits_.request_timeout;
    in_headers_ = true;
    header_bytes_ = 0;
    write_deadline_.reset();
  }
  void end_headers() { in_headers_ = false; }

  bool is_readable() const override { return buffered() > 0 || wait(POLLIN, read_deadline()); }
  bool is_writable() const override { return wait(POLLOUT, Clock::now() + limits_.read_timeout); }

  ssize_t read(char* ptr, size_t size) override {
    if (buffered() == 0 && !fill()) return -1;
    size = std::min(size, buffered());
    if (in_headers_ && (header_bytes_ += size) > kMaxHeaderBytes) return -1;
    std::memcpy(ptr, buffer_.data() + begin_, size);
    begin_ += size;
    return static_cast<ssize_t>(size);
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (!write_deadline_) write_deadline_ = Clock::now() + limits_.request_timeout;  // the whole answer
    if (!wait(POLLOUT, std::min(*write_deadline_, Clock::now() + limits_.read_timeout))) return -1;
    return ::send(sock_, ptr, size, MSG_NOSIGNAL | MSG_DONTWAIT);
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override { address(::getpeername, ip, port); }
  void get_local_ip_and_port(std::string& ip, int& port) const override { address(::getsockname, ip, port); }
  socket_t socket() const override { return sock_; }

 private:
  std::size_t buffered() const { return end_ - begin_; }

  Clock::time_point read_deadline() const {
    const Clock::time_point phase = in_headers_ ? std::min(header_deadline_, request_deadline_) : request_deadline_;
    return std::min(phase, Clock::now() + limits_.read_timeout);
  }

  /// Waits for `events` until `deadline`, in slices, so that a server stop ends the wait.
  bool wait(short events, Clock::time_point deadline) const {
    while (listener_ != INVALID_SOCKET) {
      pollfd p{sock_, events, 0};
      const int ready = ::poll(&p, 1, std::min(milliseconds_until(deadline), static_cast<int>(kPollSlice.count())));
      if (ready > 0) return (p.revents & (events | POLLHUP | POLLERR)) != 0;
      if (ready < 0 && errno != EINTR) return false;
      if (ready == 0 && Clock::now() >= deadline) return false;
    }
    return false;
  }

  bool fill() {
    if (!wait(POLLIN, read_deadline())) {
      const Clock::time_point now = Clock::now();
      if (state_ && in_headers_ && now >= header_deadline_) state_->header_timed_out = true;
      if (state_ && !in_headers_ && now >= request_deadline_) state_->request_timed_out = true;
      return false;
    }
    const ssize_t n = ::recv(sock_, buffer_.data(), buffer_.size(), 0);
    if (n <= 0) return false;
    begin_ = 0;
    end_ = static_cast<std::size_t>(n);
    return true;
  }

  template <typename Query>
  void address(Query query, std::string& ip, int& port) const {
    sockaddr_storage addr{};
    socklen_t length = sizeof addr;
    ip.clear();
    port = 0;
    if (query(sock_, reinterpret_cast<sockaddr*>(&addr), &length) != 0) return;
    char text[INET6_ADDRSTRLEN] = "";
    if (addr.ss_family == AF_INET) {
      const auto* a = reinterpret_cast<const sockaddr_in*>(&addr);
      ::inet_ntop(AF_INET, &a->sin_addr, text, sizeof text);
      port = ntohs(a->sin_port);
    } else if (addr.ss_family == AF_INET6) {
      const auto* a = reinterpret_cast<const sockaddr_in6*>(&addr);
      ::inet_ntop(AF_INET6, &a->sin6_addr, text, sizeof text);
      port = ntohs(a->sin6_port);
    }
    ip = text;
  }

  const int sock_;
  const ConnectionLimits limits_;
  const std::atomic<socket_t>& listener_;  ///< INVALID_SOCKET once the server stops
  ConnectionState* state_ = nullptr;
  std::vector<char> buffer_ = std::vector<char>(16 * 1024);
  std::size_t begin_ = 0, end_ = 0;
  bool in_headers_ = false;
  std::size_t header_bytes_ = 0;
  Clock::time_point header_deadline_{}, request_deadline_{};
  std::optional<Clock::time_point> write_deadline_;
};

/// Closes a connection without a reset: stops sending, reads and drops what the client still
/// sends (bounded in bytes and time), then closes.
void close_gracefully(int sock) {
  ::shutdown(sock, SHUT_WR);
  const Clock::time_point end = Clock::now() + kMaxDrainTime;
  std::size_t drained = 0;
  char buffer[16 * 1024];
  while (drained < kMaxDrainBytes) {
    pollfd p{sock, POLLIN, 0};
    if (::poll(&p, 1, milliseconds_until(end)) <= 0) break;
    const ssize_t n = ::recv(sock, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    drained += static_cast<std::size_t>(n);
  }
  ::close(sock);
}

/// Answers a connection the pool has no thread for (the send cannot block: MSG_DONTWAIT).
void refuse_connection(int sock) {
  static const std::string body =
      R"({"error": {"code": "too_many_connections", "message": "the service is serving its limit of connections (--max-connections); retry later"}})"
      "\n";
  const std::string answer = "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\nConnection: close\r\n"
                             "Retry-After: 1\r\nContent-Length: " +
                             std::to_string(body.size()) + "\r\n\r\n" + body;
  ::send(sock, answer.data(), answer.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
  ::shutdown(sock, SHUT_WR);
  ::close(sock);
}

/// max_connections threads, each serving one connection at a time; a connection that finds them
/// all busy is refused at once by one more thread (instead of waiting in an unbounded queue).
class ConnectionPool final : public httplib::TaskQueue {
 public:
  explicit ConnectionPool(std::size_t threads) {
    for (std::size_t i = 0; i < threads; ++i) threads_.emplace_back([this] { serve(jobs_, false); });
    threads_.emplace_back([this] { serve(refusals_, true); });
    capacity_ = threads;
  }

  void enqueue(std::function<void()> fn) override {
    {
      std::lock_guard lock(mutex_);
      (busy_ + jobs_.size() < capacity_ ? jobs_ : refusals_).push_back(std::move(fn));
    }
    wake_.notify_all();
  }

  void shutdown() override {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

 private:
  void serve(std::deque<std::function<void()>>& queue, bool refusing) {
    t_reject = refusing;
    for (;;) {
      std::function<void()> fn;
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [&] { return stopping_ || !queue.empty(); });
        if (queue.empty()) return;  // stopping, nothing left
        fn = std::move(queue.front());
        queue.pop_front();
        if (!refusing) ++busy_;
      }
      fn();
      if (!refusing) {
        std::lock_guard lock(mutex_);
        --busy_;
      }
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_, refusals_;
  std::vector<std::thread> threads_;
  std::size_t busy_ = 0, capacity_ = 0;
  bool stopping_ = false;
};

}  // namespace

ConnectionState* current_connection() { return t_connection; }

GuardedServer::GuardedServer(const ConnectionLimits& limits) : limits_(limits) {
  new_task_queue = [n = limits.max_connections] { return new ConnectionPool(n); };
}

void GuardedServer::set_listen_backlog(int backlog) {
  if (svr_sock_ != INVALID_SOCKET) ::listen(svr_sock_, backlog);  // Linux updates the backlog of a listening socket
}

bool GuardedServer::process_and_close_socket(socket_t sock) {
  if (t_reject) {
    refuse_connection(sock);
    return false;
  }
  const bool ok = serve_connection(sock);
  close_gracefully(sock);
  return ok;
}

bool GuardedServer::serve_connection(socket_t sock) {
  DeadlineStream stream(sock, limits_, svr_sock_);
  bool ok = false;
  for (std::size_t count = CPPHTTPLIB_KEEPALIVE_MAX_COUNT; count > 0 && stream.wait_for_request(svr_sock_); --count) {
    ConnectionState state;
    t_connection = &state;
    stream.begin_request(state);
    bool connection_closed = false;
    ok = process_request(stream, count == 1, connection_closed, [&](httplib::Request&) { stream.end_headers(); });
    t_connection = nullptr;
    if (!ok || connection_closed || state.close_after_response || state.header_timed_out || state.request_timed_out) break;
  }
  return ok;
}

}  // namespace tandem::service
