// mcq_link_delay: the link's delay line where the kernel has no netem qdisc
// (docs/ground-link.md). Run inside the ground's network namespace, whose
// iptables rules send every packet crossing its veth end to NFQUEUE QUEUE:
// the kernel holds each packet, this program drops it (probability LOSS) or
// lets it go DELAY s after it came (batch verdicts, in the order they came).
//   mcq_link_delay --queue N --delay-s S [--loss F] [--seed N]
// Prints "mcq_link_delay: queue N bound" once it holds the queue, and its
// counts ("packets ..., dropped ..., most held ...") when stopped (SIGTERM,
// SIGINT). Exit codes: 0 stopped, 2 bad option, 3 the queue could not be had.
// Packets the kernel could not pass up (queue or socket full) are dropped by
// the kernel and counted by it, not here.
#include <arpa/inet.h>
#include <linux/netfilter.h>
#include <linux/netfilter/nfnetlink.h>
#include <linux/netfilter/nfnetlink_queue.h>
#include <linux/netlink.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "app/delay_line.hpp"
#include "tool/cli.hpp"
#include "tool/exit_codes.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// One nfnetlink message of the queue subsystem with its attributes.
class QueueMessage {
 public:
  QueueMessage(std::uint16_t type, std::uint16_t queue, bool ack) {
    buf_.resize(NLMSG_HDRLEN + NLMSG_ALIGN(sizeof(nfgenmsg)));
    header()->nlmsg_type = static_cast<std::uint16_t>((NFNL_SUBSYS_QUEUE << 8) | type);
    header()->nlmsg_flags = static_cast<std::uint16_t>(NLM_F_REQUEST | (ack ? NLM_F_ACK : 0));
    nfgenmsg g{};
    g.nfgen_family = AF_UNSPEC;
    g.version = NFNETLINK_V0;
    g.res_id = htons(queue);
    std::memcpy(buf_.data() + NLMSG_HDRLEN, &g, sizeof g);
  }
  template <class T>
  void attr(std::uint16_t type, const T& value) {
    const std::size_t at = buf_.size();
    buf_.resize(at + NLA_ALIGN(NLA_HDRLEN + sizeof(T)));
    nlattr a{};
    a.nla_type = type;
    a.nla_len = static_cast<std::uint16_t>(NLA_HDRLEN + sizeof(T));
    std::memcpy(buf_.data() + at, &a, sizeof a);
    std::memcpy(buf_.data() + at + NLA_HDRLEN, &value, sizeof(T));
  }
  bool send(int fd) {
    header()->nlmsg_len = static_cast<std::uint32_t>(buf_.size());
    sockaddr_nl kernel{};
    kernel.nl_family = AF_NETLINK;
    return ::sendto(fd, buf_.data(), buf_.size(), 0, reinterpret_cast<sockaddr*>(&kernel), sizeof kernel) ==
           static_cast<ssize_t>(buf_.size());
  }

 private:
  nlmsghdr* header() { return reinterpret_cast<nlmsghdr*>(buf_.data()); }
  std::vector<char> buf_;
};

bool verdict(int fd, std::uint16_t queue, std::uint16_t type, std::uint32_t v, std::uint32_t id) {
  QueueMessage m(type, queue, false);
  nfqnl_msg_verdict_hdr h{};
  h.verdict = htonl(v);
  h.id = htonl(id);
  m.attr(NFQA_VERDICT_HDR, h);
  return m.send(fd);
}

// The kernel's answer to a request sent with NLM_F_ACK: "" or its error.
std::string ackError(int fd) {
  std::vector<char> b(8192);
  for (int tries = 0; tries < 16; ++tries) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 2000) <= 0) return "no answer from the kernel";
    const ssize_t n = ::recv(fd, b.data(), b.size(), 0);
    if (n < 0) return std::strerror(errno);
    int left = static_cast<int>(n);
    for (auto* nh = reinterpret_cast<nlmsghdr*>(b.data()); NLMSG_OK(nh, left); nh = NLMSG_NEXT(nh, left)) {
      if (nh->nlmsg_type != NLMSG_ERROR) continue;
      nlmsgerr e{};
      std::memcpy(&e, NLMSG_DATA(nh), sizeof e);
      return e.error == 0 ? "" : std::strerror(-e.error);
    }
  }
  return "no answer from the kernel";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mcq_link_delay: the ground link's delay and loss on an NFQUEUE (where the kernel has no netem)"};
  int queue = 0;
  mcq::ground::app::DelayLine::Config cfg;
  app.add_option("--queue", queue, "NFQUEUE number (iptables -j NFQUEUE --queue-num N)")->check(CLI::Range(0, 65535));
  app.add_option("--delay-s", cfg.delay_s, "hold every packet this long, s")->required()->check(CLI::Range(0.0, 3600.0));
  app.add_option("--loss", cfg.loss, "drop this fraction of the packets (0..1)")->check(CLI::Range(0.0, 1.0));
  app.add_option("--seed", cfg.seed, "seed of the loss draws");
  mcq::tool::addVersionFlag(app, "mcq_link_delay");
  if (const auto rc = mcq::tool::parseCommandLine(app, argc, argv)) return *rc;
  const auto q = static_cast<std::uint16_t>(queue);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);

  const int fd = ::socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_NETFILTER);
  if (fd < 0) {
    std::fprintf(stderr, "mcq_link_delay: no netfilter netlink socket: %s\n", std::strerror(errno));
    return mcq::tool::kExitRuntimeFailure;
  }
  // Packet notices are small (metadata only), but a burst must not overflow.
  const int rcvbuf = 16 << 20;
  if (::setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf) != 0)
    ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  sockaddr_nl local{};
  local.nl_family = AF_NETLINK;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0) {
    std::fprintf(stderr, "mcq_link_delay: cannot bind the netlink socket: %s\n", std::strerror(errno));
    return mcq::tool::kExitRuntimeFailure;
  }
  {
    // Bind the queue, metadata only (the packet stays in the kernel), and
    // room for the packets of a long delay (the kernel's default is 1024).
    QueueMessage m(NFQNL_MSG_CONFIG, q, true);
    nfqnl_msg_config_cmd cmd{};
    cmd.command = NFQNL_CFG_CMD_BIND;
    m.attr(NFQA_CFG_CMD, cmd);
    nfqnl_msg_config_params params{};
    params.copy_range = htonl(0);
    params.copy_mode = NFQNL_COPY_META;
    m.attr(NFQA_CFG_PARAMS, params);
    const std::uint32_t maxlen = htonl(1u << 17);
    m.attr(NFQA_CFG_QUEUE_MAXLEN, maxlen);
    const bool sent = m.send(fd);
    const std::string err = sent ? ackError(fd) : std::strerror(errno);
    if (!err.empty()) {
      std::fprintf(stderr, "mcq_link_delay: cannot bind NFQUEUE %d: %s (root, in the namespace of the rules?)\n", queue,
                   err.c_str());
      return mcq::tool::kExitRuntimeFailure;
    }
  }
  std::printf("mcq_link_delay: queue %d bound (delay %g s, loss %g)\n", queue, cfg.delay_s, cfg.loss);
  std::fflush(stdout);

  mcq::ground::app::DelayLine line(cfg);
  std::vector<char> buf(1 << 17);
  std::uint64_t overruns = 0, send_failures = 0;
  while (!g_stop.load()) {
    if (const auto id = line.due(now_s()))
      if (!verdict(fd, q, NFQNL_MSG_VERDICT_BATCH, NF_ACCEPT, *id)) ++send_failures;
    const double wait_s = line.nextDue_s() - now_s();
    const int timeout_ms = !std::isfinite(wait_s) ? 100 : wait_s <= 0.0 ? 0 : std::min(100, static_cast<int>(std::ceil(wait_s * 1000.0)));
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) continue;
    const ssize_t n = ::recv(fd, buf.data(), buf.size(), MSG_DONTWAIT);
    if (n < 0) {
      // ENOBUFS: notices were lost; their packets are still held by the
      // kernel and go with the next batch verdict.
      if (errno == ENOBUFS) ++overruns;
      continue;
    }
    const double t = now_s();
    int left = static_cast<int>(n);
    for (auto* nh = reinterpret_cast<nlmsghdr*>(buf.data()); NLMSG_OK(nh, left); nh = NLMSG_NEXT(nh, left)) {
      if (nh->nlmsg_type != ((NFNL_SUBSYS_QUEUE << 8) | NFQNL_MSG_PACKET)) continue;
      const auto* body = static_cast<const char*>(NLMSG_DATA(nh)) + NLMSG_ALIGN(sizeof(nfgenmsg));
      int alen = static_cast<int>(nh->nlmsg_len) - static_cast<int>(NLMSG_HDRLEN + NLMSG_ALIGN(sizeof(nfgenmsg)));
      while (alen >= static_cast<int>(NLA_HDRLEN)) {
        nlattr a{};
        std::memcpy(&a, body, sizeof a);
        if (a.nla_len < NLA_HDRLEN || a.nla_len > alen) break;
        if ((a.nla_type & NLA_TYPE_MASK) == NFQA_PACKET_HDR && a.nla_len >= NLA_HDRLEN + sizeof(nfqnl_msg_packet_hdr)) {
          nfqnl_msg_packet_hdr h{};
          std::memcpy(&h, body + NLA_HDRLEN, sizeof h);
          const std::uint32_t id = ntohl(h.packet_id);
          if (!line.arrived(id, t) && !verdict(fd, q, NFQNL_MSG_VERDICT, NF_DROP, id)) ++send_failures;
          break;
        }
        const int step = static_cast<int>(NLA_ALIGN(a.nla_len));
        body += step;
        alen -= step;
      }
    }
  }
  const auto& s = line.stats();
  std::printf("mcq_link_delay: packets %llu, dropped %llu, let go %llu, most held %zu, notices lost %llu, "
              "verdicts not sent %llu\n",
              static_cast<unsigned long long>(s.packets), static_cast<unsigned long long>(s.dropped),
              static_cast<unsigned long long>(s.released), s.most_held, static_cast<unsigned long long>(overruns),
              static_cast<unsigned long long>(send_failures));
  ::close(fd);
  return mcq::tool::kExitOk;
}
