// Jobs: list, get, server-sent events, cancel.
#include "body_fields.hpp"
#include "daemon.hpp"

namespace handeye::server {

void add_job_routes(Daemon& d) {
  auto find = [&d](const std::string& id) {
    std::shared_ptr<Job> job = d.jobs->find(id);
    if (!job)
      throw ApiError(404, "job_not_found", "no running or recent job '" + id + "'", "id",
                     "GET /v1/jobs lists the jobs");
    return job;
  };
  d.router.add("GET", "/v1/jobs", [&d](Request&) {
    return Response::json({{"jobs", d.jobs->list()}});
  });
  d.router.add("GET", "/v1/jobs/{id}", [&d, find](Request& request) {
    if (std::shared_ptr<Job> job = d.jobs->find(request.param("id")))
      return Response::json(job->snapshot());
    for (const Json& stored : d.jobs->list())  // from an earlier run of the daemon
      if (stored.value("id", "") == request.param("id")) return Response::json(stored);
    find(request.param("id"));
    return Response{};
  });
  d.router.add("GET", "/v1/jobs/{id}/events", [find](Request& request) {
    Response r;
    r.events = std::make_shared<JobEventStream>(find(request.param("id")));
    r.content_type = "text/event-stream";
    return r;
  });
  d.router.add(
      "POST", "/v1/jobs/{id}/cancel",
      [&d, find](Request& request) {
        std::shared_ptr<Job> job = find(request.param("id"));
        if (job->finished())
          throw ApiError(409, "job_finished", "job " + job->id() + " has already finished", "id",
                         "nothing to cancel");
        job->request_cancel();
        d.devices->robot().stop();  // the move in progress ends at once
        job->wait(static_cast<int>(d.devices->timeout().count()));
        return Response::json(job->snapshot(), 202);
      },
      true);
}

}  // namespace handeye::server
