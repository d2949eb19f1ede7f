#version 300 es
precision mediump float;
precision highp int;

uniform highp sampler2D diffuseSampler;
uniform highp sampler2D detailSampler;
uniform highp sampler2D normalSampler;
uniform highp samplerCube environmentSampler;
uniform highp sampler2D lookupSampler;

in highp vec2 v_TEXCOORD0;
in highp vec3 v_TEXCOORD1;
in highp vec3 v_TEXCOORD2;
layout(location = 0) out highp vec4 o_COLOR0;

void main()
{
    highp vec4 _170 = texture(diffuseSampler, v_TEXCOORD0);
    o_COLOR0 = (_170 * texture(detailSampler, v_TEXCOORD0 * 8.0) + (texture(environmentSampler, reflect(normalize(v_TEXCOORD2), normalize((v_TEXCOORD1 + (texture(normalSampler, v_TEXCOORD0).xyz * 2.0)) - vec3(1.0)))) * 0.25)) + (texture(lookupSampler, vec2(_170.x, 0.5)) * 0.100000001490116119384765625);
}

