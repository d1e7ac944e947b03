// halo_exchange: what one step's halo exchange costs per element and per message, the figures
// reports/scaling.md builds on. Each process holds 8 n elements (u and phi, as the step loop
// keeps them), packs u and phi (48 bytes) of n of them chosen at random (in ascending order, as
// a halo list is) for each of its partners, sends each partner its buffer, receives as many,
// and unpacks them into n halo slots chosen so: the gather, the messages and the scatter of a halo exchange, timed
// apart over many steps. The partners are the processes +-1, +-2, ... around a ring.
//
//   mpirun -np N halo_exchange [--partners K] [--steps S] [--rounds R]
//
// For each n in 1, 10, 100, ..., 1e5 it prints the fastest of R rounds (the slowest process
// of each round): pack and unpack in ns per element, and the messages' time per step in us
// (waiting included), with per element and per message figures from the least-squares line
// through them.
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace {

struct Args {
  int partners = 2, steps = 200, rounds = 3;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int k = 1; k < argc; ++k) {
    const std::string s = argv[k];
    auto value = [&](int lo) {
      const int v = k + 1 < argc ? std::atoi(argv[++k]) : 0;
      if (v < lo) {
        std::fprintf(stderr, "halo_exchange: %s needs an integer >= %d\n", s.c_str(), lo);
        MPI_Abort(MPI_COMM_WORLD, 2);
      }
      return v;
    };
    if (s == "--partners") a.partners = value(1);
    else if (s == "--steps") a.steps = value(1);
    else if (s == "--rounds") a.rounds = value(1);
    else {
      std::fprintf(stderr, "halo_exchange: unknown argument %s\n", s.c_str());
      MPI_Abort(MPI_COMM_WORLD, 2);
    }
  }
  return a;
}

struct Times {
  double pack = 0, messages = 0, unpack = 0;  // seconds per step
};

// One round: `steps` exchanges of n elements with each partner.
Times round(long n, const Args& a, int rank, int size, std::mt19937_64& rng) {
  const int partners = std::min(a.partners, size - 1);
  const long held = 8 * n;
  std::vector<double> u(3 * held), phi(3 * held), halo_u(3 * held), halo_phi(3 * held);
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = phi[k] = static_cast<double>(k);
  std::uniform_int_distribution<long> pick(0, held - 1);
  std::vector<std::vector<long>> send_idx(partners), recv_idx(partners);
  for (int p = 0; p < partners; ++p) {
    for (long k = 0; k < n; ++k) {
      send_idx[p].push_back(pick(rng));
      recv_idx[p].push_back(pick(rng));
    }
    std::sort(send_idx[p].begin(), send_idx[p].end());  // ascending, as a halo list is
    std::sort(recv_idx[p].begin(), recv_idx[p].end());
  }
  std::vector<std::vector<double>> out(partners, std::vector<double>(6 * n)), in(out);
  std::vector<MPI_Request> req(2 * partners);
  auto partner = [&](int p, int sign) {  // +-1, +-2, ... around the ring
    const int d = (p / 2 + 1) * (p % 2 ? -1 : 1) * sign;
    return ((rank + d) % size + size) % size;
  };
  Times t;
  MPI_Barrier(MPI_COMM_WORLD);
  for (int s = 0; s < a.steps; ++s) {
    const double t0 = MPI_Wtime();
    for (int p = 0; p < partners; ++p) {
      double* b = out[p].data();
      for (long e : send_idx[p]) {
        std::memcpy(b, &u[3 * e], 3 * sizeof(double));
        std::memcpy(b + 3, &phi[3 * e], 3 * sizeof(double));
        b += 6;
      }
    }
    const double t1 = MPI_Wtime();
    for (int p = 0; p < partners; ++p) {
      MPI_Irecv(in[p].data(), static_cast<int>(6 * n), MPI_DOUBLE, partner(p, -1), p, MPI_COMM_WORLD, &req[2 * p]);
      MPI_Isend(out[p].data(), static_cast<int>(6 * n), MPI_DOUBLE, partner(p, +1), p, MPI_COMM_WORLD,
                &req[2 * p + 1]);
    }
    MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
    const double t2 = MPI_Wtime();
    for (int p = 0; p < partners; ++p) {
      const double* b = in[p].data();
      for (long e : recv_idx[p]) {
        std::memcpy(&halo_u[3 * e], b, 3 * sizeof(double));
        std::memcpy(&halo_phi[3 * e], b + 3, 3 * sizeof(double));
        b += 6;
      }
    }
    const double t3 = MPI_Wtime();
    t.pack += t1 - t0;
    t.messages += t2 - t1;
    t.unpack += t3 - t2;
  }
  // the slowest process's times
  std::array<double, 3> mine{t.pack / a.steps, t.messages / a.steps, t.unpack / a.steps}, worst{};
  MPI_Allreduce(mine.data(), worst.data(), 3, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return {worst[0], worst[1], worst[2]};
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const Args a = parse(argc, argv);
  if (size < 2) {
    if (rank == 0) std::fprintf(stderr, "halo_exchange: start it with mpirun -np 2 or more\n");
    MPI_Finalize();
    return 2;
  }
  const int partners = std::min(a.partners, size - 1);
  std::mt19937_64 rng(1234 + rank);
  if (rank == 0)
    std::printf("halo_exchange: %d processes, %d partners each, %d steps per round, fastest of %d rounds\n"
                "%10s %14s %16s %14s\n",
                size, partners, a.steps, a.rounds, "elements", "pack ns/elem", "messages us/step",
                "unpack ns/elem");
  std::vector<double> x, y;  // elements per step and per message, messages' time
  for (long n = 1; n <= 100000; n *= 10) {
    Times best{1e30, 1e30, 1e30};
    for (int r = 0; r < a.rounds; ++r) {
      const Times t = round(n, a, rank, size, rng);
      best = {std::min(best.pack, t.pack), std::min(best.messages, t.messages), std::min(best.unpack, t.unpack)};
    }
    const double per = static_cast<double>(n) * partners;
    if (rank == 0)
      std::printf("%10ld %14.2f %16.2f %14.2f\n", n, 1e9 * best.pack / per, 1e6 * best.messages,
                  1e9 * best.unpack / per);
    x.push_back(static_cast<double>(n));
    y.push_back(best.messages / partners);
  }
  // messages' time per partner = latency + n * (48 bytes / bandwidth), least squares
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  const double m = static_cast<double>(x.size()), slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
  if (rank == 0)
    std::printf("per message %.2f us (at 1 element), per element %.2f ns (48 bytes: %.2f GB/s)\n",
                1e6 * y[0], 1e9 * slope, 48.0 / slope / 1e9);
  MPI_Finalize();
  return 0;
}
