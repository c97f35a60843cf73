#pragma once
// The service's connections, on top of httplib: a bounded pool of connection threads (one more
// connection than it has threads is answered 503 and closed at once), and each connection read
// under deadlines, so that slow clients cannot hold the threads: the request line and headers
// must arrive within --header-timeout, a whole request within --request-timeout, and no read or
// write may wait longer than --read-timeout. A connection closed with request bytes unread is
// drained first (bounded), so that the client reads its answer instead of a reset.
//
// httplib 0.11 (Debian 12) has per-read timeouts only, a listen backlog of 5 compiled in, and
// an unbounded connection queue; it lets a subclass take over the connection loop
// (process_and_close_socket) and keeps its request parsing (process_request).

#include <atomic>
#include <chrono>
#include <string>

#include "service/httplib_include.hpp"  // last among the includes of a file that includes this

namespace tandem::service {

struct ConnectionLimits {
  std::size_t max_connections = 64;
  std::chrono::milliseconds read_timeout{5000};
  std::chrono::milliseconds header_timeout{10000};
  std::chrono::milliseconds request_timeout{60000};
  std::chrono::milliseconds keep_alive_timeout{5000};  ///< idle time between requests
};

/// State of the connection the calling thread serves (null outside a connection thread):
/// handlers read it and ask for the connection to be closed after their answer.
struct ConnectionState {
  bool close_after_response = false;  ///< set by a handler that answered without reading the body
  bool header_timed_out = false;      ///< the request line and headers did not arrive in time
  bool request_timed_out = false;     ///< the body did not arrive in time
};
ConnectionState* current_connection();

class GuardedServer : public httplib::Server {
 public:
  explicit GuardedServer(const ConnectionLimits& limits);
  /// Raises the listen backlog of the bound socket (httplib's compiled value is 5: 16 clients
  /// overflowed it). Call after bind_to_port / bind_to_any_port.
  void set_listen_backlog(int backlog);

 private:
  bool process_and_close_socket(socket_t sock) override;
  bool serve_connection(socket_t sock);

  const ConnectionLimits limits_;
};

}  // namespace tandem::service
