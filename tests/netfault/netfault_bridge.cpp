// A userspace impairment bridge for the network-fault suite (README.md here):
// reads every Ethernet frame arriving on one interface with an AF_PACKET raw
// socket and re-sends it on the other after loss, delay with jitter,
// reordering or a partition, the parameters `tc netem` would take. Layer 2,
// so ARP and the DDS multicast discovery pass like any other frame.
//
//   netfault_bridge IFACE_A IFACE_B SEED
//
// Commands on stdin, one per line (answers on stdout, one line each):
//   set loss=P delay_ms=D jitter_ms=J reorder=P reorder_gap_ms=G partition=0|1
//       (any subset; the rest keep their values) → "ok"
//   stats → one JSON line of counters per direction
//   quit
#include <arpa/inet.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <iostream>
#include <queue>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Impairment {
  double loss = 0.0;           // probability a frame is dropped
  double delay_s = 0.0;        // every frame waits this long ...
  double jitter_s = 0.0;       // ... plus uniform(-jitter, +jitter), never below 0
  double reorder = 0.0;        // probability a frame is held back reorder_gap more
  double reorder_gap_s = 0.010;
  bool partition = false;      // drop everything
};

struct Counters {
  std::uint64_t received = 0, forwarded = 0, lost = 0, partitioned = 0, reordered = 0, send_errors = 0,
                csum_cleared = 0;
  std::size_t max_queued = 0;
  std::uint64_t kernel_drops = 0;
};

struct Pending {
  double due = 0.0;
  std::uint64_t order = 0;  // ties keep arrival order
  int out = 0;              // index of the output socket
  std::vector<std::uint8_t> frame;
  bool operator>(const Pending& o) const { return due != o.due ? due > o.due : order > o.order; }
};

double now_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

int open_socket(const char* name, int& index) {
  index = static_cast<int>(if_nametoindex(name));
  if (index == 0) {
    std::fprintf(stderr, "netfault_bridge: no interface %s\n", name);
    return -1;
  }
  const int fd = socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
  if (fd < 0) {
    std::perror("netfault_bridge: socket(AF_PACKET)");
    return -1;
  }
  sockaddr_ll address{};
  address.sll_family = AF_PACKET;
  address.sll_protocol = htons(ETH_P_ALL);
  address.sll_ifindex = index;
  if (bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0) {
    std::perror("netfault_bridge: bind");
    return -1;
  }
  const int one = 1;
  // Our own transmissions must not come back as input (a loop).
  setsockopt(fd, SOL_PACKET, PACKET_IGNORE_OUTGOING, &one, sizeof(one));
  // The frame's checksum status: veth leaves UDP checksums to "hardware".
  setsockopt(fd, SOL_PACKET, PACKET_AUXDATA, &one, sizeof(one));
  // Room for a key frame's burst of RTP packets while the bridge is not
  // scheduled (a loaded machine): the kernel's drops are counted in stats.
  const int buffer = 8 << 20;
  setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &buffer, sizeof(buffer));
  setsockopt(fd, SOL_SOCKET, SO_SNDBUFFORCE, &buffer, sizeof(buffer));
  packet_mreq promiscuous{};
  promiscuous.mr_ifindex = index;
  promiscuous.mr_type = PACKET_MR_PROMISC;
  setsockopt(fd, SOL_PACKET, PACKET_ADD_MEMBERSHIP, &promiscuous, sizeof(promiscuous));
  return fd;
}

// A frame from a veth may carry a partial UDP checksum (offloaded, never
// computed); re-sent as is, the receiver would drop it. 0 means "no
// checksum" for UDP over IPv4, which every receiver accepts.
bool clear_partial_udp_checksum(std::vector<std::uint8_t>& frame) {
  if (frame.size() < 14 + 20 + 8) return false;
  if (frame[12] != 0x08 || frame[13] != 0x00) return false;  // IPv4
  const std::size_t ihl = static_cast<std::size_t>(frame[14] & 0x0f) * 4;
  if (frame[14 + 9] != 17 || frame.size() < 14 + ihl + 8) return false;  // UDP
  const unsigned fragment_offset = ((frame[14 + 6] & 0x1f) << 8) | frame[14 + 7];
  if (fragment_offset != 0) return false;
  frame[14 + ihl + 6] = 0;
  frame[14 + ihl + 7] = 0;
  return true;
}

bool parse_set(const std::string& line, Impairment& imp) {
  std::istringstream words(line);
  std::string word;
  words >> word;  // "set"
  while (words >> word) {
    const auto eq = word.find('=');
    if (eq == std::string::npos) return false;
    const std::string key = word.substr(0, eq);
    double value = 0.0;
    try {
      value = std::stod(word.substr(eq + 1));
    } catch (...) {
      return false;
    }
    if (key == "loss") imp.loss = value;
    else if (key == "delay_ms") imp.delay_s = value * 1e-3;
    else if (key == "jitter_ms") imp.jitter_s = value * 1e-3;
    else if (key == "reorder") imp.reorder = value;
    else if (key == "reorder_gap_ms") imp.reorder_gap_s = value * 1e-3;
    else if (key == "partition") imp.partition = value != 0.0;
    else return false;
  }
  return true;
}

std::string stats_json(Counters (&c)[2], const int (&fd)[2], const char* a, const char* b) {
  for (int d = 0; d < 2; ++d) {
    // Frames the kernel dropped before the bridge read them (cumulative).
    tpacket_stats kernel{};
    socklen_t length = sizeof(kernel);
    if (getsockopt(fd[d], SOL_PACKET, PACKET_STATISTICS, &kernel, &length) == 0) c[d].kernel_drops += kernel.tp_drops;
  }
  std::ostringstream out;
  out << "{";
  for (int d = 0; d < 2; ++d) {
    out << (d ? "," : "") << "\"" << (d ? b : a) << "_to_" << (d ? a : b) << "\":{\"received\":" << c[d].received
        << ",\"forwarded\":" << c[d].forwarded << ",\"lost\":" << c[d].lost << ",\"partitioned\":"
        << c[d].partitioned << ",\"reordered\":" << c[d].reordered << ",\"send_errors\":" << c[d].send_errors
        << ",\"csum_cleared\":" << c[d].csum_cleared << ",\"max_queued\":" << c[d].max_queued << ",\"kernel_drops\":" << c[d].kernel_drops << "}";
  }
  out << "}";
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: netfault_bridge IFACE_A IFACE_B SEED\n");
    return 2;
  }
  int index[2] = {0, 0};
  const int fd[2] = {open_socket(argv[1], index[0]), open_socket(argv[2], index[1])};
  if (fd[0] < 0 || fd[1] < 0) return 1;
  std::mt19937_64 random(std::stoull(argv[3]));
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Impairment imp;
  Counters counters[2];
  std::priority_queue<Pending, std::vector<Pending>, std::greater<>> queue;
  std::size_t queued[2] = {0, 0};
  std::uint64_t order = 0;
  std::string input;
  std::vector<std::uint8_t> buffer(65536 + 64);
  std::printf("ready\n");
  std::fflush(stdout);

  for (;;) {
    double now = now_s();
    while (!queue.empty() && queue.top().due <= now) {
      const Pending& p = queue.top();
      sockaddr_ll to{};
      to.sll_family = AF_PACKET;
      to.sll_ifindex = index[p.out];
      to.sll_halen = ETH_ALEN;
      std::memcpy(to.sll_addr, p.frame.data(), ETH_ALEN);
      const int direction = 1 - p.out;
      if (sendto(fd[p.out], p.frame.data(), p.frame.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to)) < 0)
        ++counters[direction].send_errors;
      else
        ++counters[direction].forwarded;
      --queued[direction];
      queue.pop();
    }
    // Sleep until the next frame is due (ns precision, no spinning).
    const double wait = queue.empty() ? 0.1 : std::max(0.0, queue.top().due - now);
    timespec timeout{static_cast<time_t>(wait), static_cast<long>((wait - std::floor(wait)) * 1e9)};
    pollfd fds[3] = {{fd[0], POLLIN, 0}, {fd[1], POLLIN, 0}, {STDIN_FILENO, POLLIN, 0}};
    if (ppoll(fds, 3, &timeout, nullptr) < 0 && errno != EINTR) return 1;
    for (int d = 0; d < 2; ++d) {
      if (!(fds[d].revents & POLLIN)) continue;
      for (;;) {
        char control[CMSG_SPACE(sizeof(tpacket_auxdata))];
        iovec iov{buffer.data(), buffer.size()};
        sockaddr_ll from{};
        msghdr msg{};
        msg.msg_name = &from;
        msg.msg_namelen = sizeof(from);
        msg.msg_iov = &iov;
        msg.msg_iovlen = 1;
        msg.msg_control = control;
        msg.msg_controllen = sizeof(control);
        const ssize_t n = recvmsg(fd[d], &msg, MSG_DONTWAIT);
        if (n <= 0) break;
        if (from.sll_pkttype == PACKET_OUTGOING) continue;
        bool partial = false;
        for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
          if (c->cmsg_level == SOL_PACKET && c->cmsg_type == PACKET_AUXDATA) {
            tpacket_auxdata aux{};
            std::memcpy(&aux, CMSG_DATA(c), sizeof(aux));
            partial = (aux.tp_status & TP_STATUS_CSUMNOTREADY) != 0;
          }
        }
        Counters& c = counters[d];
        ++c.received;
        if (imp.partition) {
          ++c.partitioned;
          continue;
        }
        if (imp.loss > 0.0 && uniform(random) < imp.loss) {
          ++c.lost;
          continue;
        }
        double delay = imp.delay_s;
        if (imp.jitter_s > 0.0) delay += (2.0 * uniform(random) - 1.0) * imp.jitter_s;
        if (imp.reorder > 0.0 && uniform(random) < imp.reorder) {
          delay += imp.reorder_gap_s;
          ++c.reordered;
        }
        Pending p;
        p.due = now_s() + std::max(0.0, delay);
        p.order = order++;
        p.out = 1 - d;
        p.frame.assign(buffer.begin(), buffer.begin() + n);
        if (partial && clear_partial_udp_checksum(p.frame)) ++c.csum_cleared;
        queue.push(std::move(p));
        c.max_queued = std::max(c.max_queued, ++queued[d]);
      }
    }
    if (fds[2].revents & (POLLIN | POLLHUP)) {
      char chunk[512];
      const ssize_t n = read(STDIN_FILENO, chunk, sizeof(chunk));
      if (n <= 0) return 0;  // the driver went away
      input.append(chunk, static_cast<std::size_t>(n));
      std::size_t end;
      while ((end = input.find('\n')) != std::string::npos) {
        const std::string line = input.substr(0, end);
        input.erase(0, end + 1);
        if (line.rfind("set", 0) == 0) {
          std::printf(parse_set(line, imp) ? "ok\n" : "error: %s\n", line.c_str());
        } else if (line == "stats") {
          std::printf("%s\n", stats_json(counters, fd, argv[1], argv[2]).c_str());
        } else if (line == "quit") {
          return 0;
        } else {
          std::printf("error: unknown command %s\n", line.c_str());
        }
        std::fflush(stdout);
      }
    }
  }
}
