#version 120

uniform vec4 Globals[32];
uniform sampler2D sceneSampler;
uniform sampler2D bloomSampler;

varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _158 = texture2D(sceneSampler, v_TEXCOORD0);
    vec3 _163 = _158.xyz;
    vec3 _174 = texture2D(bloomSampler, v_TEXCOORD0).xyz;
    gl_FragData[0] = vec4((clamp(mix(vec3(dot(_163, vec3(0.2125999927520751953125, 0.715200006961822509765625, 0.072200000286102294921875))), _163, vec3(Globals[31].w)) * Globals[31].y, vec3(0.0), vec3(1.0)) - vec3(1.0)) * (vec3(1.0) - clamp(mix(vec3(dot(_174, vec3(0.2125999927520751953125, 0.715200006961822509765625, 0.072200000286102294921875))), _174, vec3(Globals[31].z)) * Globals[31].x, vec3(0.0), vec3(1.0))) + vec3(1.0), _158.w);
}

